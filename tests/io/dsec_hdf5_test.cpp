#include "io/dsec_hdf5_format.hpp"

#include <algorithm>
#include <dlfcn.h>
#include <H5PLpublic.h>
#include <hdf5.h>

#include <gtest/gtest.h>

#include "io/event_files.hpp"
#include "test_support.hpp"

namespace imd {
namespace {

// Writes a DSEC-layout file with the HDF5 API itself (DSEC's own types: uint16 x/y, uint32 t,
// uint8 p, int64 t_offset, uint64 ms_to_idx), chunked and deflated as DSEC's files are.
enum class Compression { deflate, blosc };
constexpr H5Z_filter_t kBloscFilter = 32001;  // the registered id of the Blosc HDF5 filter

void write_dsec(const std::string& path, const EventBuffer& events, std::int64_t t_offset, std::size_t y_length_delta = 0,
                Compression compression = Compression::deflate) {
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t group = H5Gcreate2(file, "events", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const auto dataset = [&](const char* name, hid_t type, const void* data, std::size_t n) {
    const hsize_t dims = n, chunk = 1000;
    const hid_t space = H5Screate_simple(1, &dims, nullptr);
    const hid_t props = H5Pcreate(H5P_DATASET_CREATE);
    if (n >= chunk) {
      H5Pset_chunk(props, 1, &chunk);
      if (compression == Compression::deflate) {
        H5Pset_deflate(props, 4);
      } else {
        const unsigned values[7] = {0, 0, 0, 0, 5, 1, 0};  // level 5, byte shuffle, blosclz
        H5Pset_filter(props, kBloscFilter, H5Z_FLAG_MANDATORY, 7, values);
      }
    }
    const hid_t d = H5Dcreate2(group, name, type, space, H5P_DEFAULT, props, H5P_DEFAULT);
    H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
    H5Dclose(d);
    H5Pclose(props);
    H5Sclose(space);
  };
  std::vector<std::uint16_t> x, y;
  std::vector<std::uint32_t> t;
  std::vector<std::uint8_t> p;
  for (const Event& e : events) {
    x.push_back(e.x);
    y.push_back(e.y);
    t.push_back(static_cast<std::uint32_t>(e.t - t_offset));
    p.push_back(e.p);
  }
  for (std::size_t i = 0; i < y_length_delta; ++i) y.push_back(0);
  dataset("x", H5T_NATIVE_UINT16, x.data(), x.size());
  dataset("y", H5T_NATIVE_UINT16, y.data(), y.size());
  dataset("t", H5T_NATIVE_UINT32, t.data(), t.size());
  dataset("p", H5T_NATIVE_UINT8, p.data(), p.size());
  H5Gclose(group);
  const hid_t scalar = H5Screate(H5S_SCALAR);
  const hid_t off = H5Dcreate2(file, "t_offset", H5T_NATIVE_INT64, scalar, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(off, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, &t_offset);
  H5Dclose(off);
  H5Sclose(scalar);
  // ms_to_idx[k]: index of the first event with t >= k ms.
  std::vector<std::uint64_t> ms_to_idx;
  const std::uint32_t last_ms = t.empty() ? 0 : t.back() / 1000;
  for (std::uint32_t ms = 0; ms <= last_ms; ++ms)
    ms_to_idx.push_back(static_cast<std::uint64_t>(std::lower_bound(t.begin(), t.end(), ms * 1000) - t.begin()));
  const hsize_t n = ms_to_idx.size();
  const hid_t space = H5Screate_simple(1, &n, nullptr);
  const hid_t m = H5Dcreate2(file, "ms_to_idx", H5T_NATIVE_UINT64, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(m, H5T_NATIVE_UINT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, ms_to_idx.data());
  H5Dclose(m);
  H5Sclose(space);
  H5Fclose(file);
}

TEST(DsecHdf5, ReadsTheLayoutInBlocksAddingTOffset) {
  test::TempDir dir;
  const std::string path = dir.file("events.h5");
  const std::int64_t t_offset = 1600000000000000;
  const EventBuffer events = test::synthetic_events(150000, {640, 480}, 5, t_offset);  // > 2 read blocks
  write_dsec(path, events, t_offset);
  EXPECT_EQ(detect_format(path), EventFormat::hdf5);
  auto reader = open_event_reader(path);
  EXPECT_EQ(reader->info().geometry, (SensorGeometry{640, 480})) << "DSEC's sensor when none is given";
  EXPECT_EQ(test::read_all(*reader, 777), events);
}

// Blosc keeps a global context it never frees; once HDF5 unloads the plugin at exit nothing
// points to it and LeakSanitizer reports it. Loading the plugin once more with RTLD_NODELETE
// keeps it mapped, so the context stays reachable, as it is in any process that uses it.
void keep_blosc_plugin_loaded() {
  char folder[4096] = {0};
  if (H5PLget(0, folder, sizeof folder) <= 0) return;
  dlopen((std::string(folder) + "/libH5Zblosc.so").c_str(), RTLD_NOW | RTLD_NODELETE);
}

TEST(DsecHdf5, ReadsBloscCompressedFilesThroughDebiansFilterPlugin) {
  // DSEC distributes its event files compressed with Blosc; Debian's
  // hdf5-filter-plugin-blosc-serial (installed by scripts/install-deps.sh) provides the filter.
  test::TempDir dir;
  const std::string path = dir.file("blosc.h5");
  const EventBuffer events = test::synthetic_events(70000, {640, 480}, 9, 0);
  keep_blosc_plugin_loaded();
  ASSERT_GT(H5Zfilter_avail(kBloscFilter), 0) << "the Blosc filter plugin is not installed";
  write_dsec(path, events, 0, 0, Compression::blosc);
  DsecHdf5Reader reader(path, std::nullopt);
  EXPECT_EQ(test::read_all(reader), events);
}

TEST(DsecHdf5, InconsistentOrMissingDatasetsAreNamed) {
  test::TempDir dir;
  const std::string path = dir.file("bad.h5");
  write_dsec(path, test::synthetic_events(10, {640, 480}), 0, 3);
  try {
    DsecHdf5Reader r(path, std::nullopt);
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": events/y has 13 elements but events/x has 10");
  }
  const std::string other = dir.file("other.h5");
  const hid_t f = H5Fcreate(other.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  H5Fclose(f);
  try {
    DsecHdf5Reader r(other, std::nullopt);
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_EQ(std::string(e.what()), other + ": no dataset events/x (expected the DSEC layout)");
  }
  const std::string truncated = dir.file("cut.h5");
  test::write_bytes(truncated, test::read_bytes(path).substr(0, 900));
  EXPECT_THROW(DsecHdf5Reader(truncated, std::nullopt), FormatError);
}

TEST(DsecHdf5, EventsOffTheSensorNameTheirIndex) {
  test::TempDir dir;
  const std::string path = dir.file("off.h5");
  write_dsec(path, {make_event(0, 1, 1, 1), make_event(5, 700, 2, 0)}, 0);
  DsecHdf5Reader r(path, std::nullopt);
  try {
    test::read_all(r);
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": event 1: event at (700, 2) is outside the 640x480 sensor");
  }
}

}  // namespace
}  // namespace imd
