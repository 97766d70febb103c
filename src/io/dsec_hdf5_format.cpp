#include "io/dsec_hdf5_format.hpp"

#include <hdf5.h>

#include "io/format_error.hpp"

namespace imd {

namespace {

constexpr std::size_t kBlock = 1 << 16;
const char* const kNames[4] = {"events/x", "events/y", "events/t", "events/p"};

std::uint64_t length_of(hid_t dataset, const std::string& path, const char* name) {
  const hid_t space = H5Dget_space(dataset);
  hsize_t dims[2] = {0, 0};
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank == 1) H5Sget_simple_extent_dims(space, dims, nullptr);
  H5Sclose(space);
  if (rank != 1) throw FormatError::in_file(path, std::string("dataset ") + name + " is not one-dimensional");
  return dims[0];
}

void read_block(hid_t dataset, hid_t type, std::uint64_t start, std::size_t n, void* out, const std::string& path,
                const char* name) {
  const hid_t file_space = H5Dget_space(dataset);
  const hsize_t offset = start, count = n;
  H5Sselect_hyperslab(file_space, H5S_SELECT_SET, &offset, nullptr, &count, nullptr);
  const hid_t memory = H5Screate_simple(1, &count, nullptr);
  const herr_t rc = H5Dread(dataset, type, memory, file_space, H5P_DEFAULT, out);
  H5Sclose(memory);
  H5Sclose(file_space);
  if (rc < 0)
    throw FormatError::in_file(path, std::string("cannot read ") + name + " elements " + std::to_string(start) + ".." +
                                         std::to_string(start + n) + " (corrupt, or compressed with a filter this HDF5 lacks)");
}

}  // namespace

DsecHdf5Reader::DsecHdf5Reader(const std::string& path, std::optional<SensorGeometry> geometry, std::int64_t reorder_window_us)
    : x_(kBlock), y_(kBlock), t_(kBlock), p_(kBlock) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors become FormatError, not stderr noise
  file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file_ < 0) throw FormatError::in_file(path, "not a readable HDF5 file");
  for (int i = 0; i < 4; ++i) {
    if (H5Lexists(file_, "events", H5P_DEFAULT) <= 0 || H5Lexists(file_, kNames[i], H5P_DEFAULT) <= 0)
      throw FormatError::in_file(path, std::string("no dataset ") + kNames[i] + " (expected the DSEC layout)");
    datasets_[i] = H5Dopen2(file_, kNames[i], H5P_DEFAULT);
    if (datasets_[i] < 0) throw FormatError::in_file(path, std::string("cannot open dataset ") + kNames[i]);
  }
  count_ = length_of(datasets_[0], path, kNames[0]);
  for (int i = 1; i < 4; ++i)
    if (const auto n = length_of(datasets_[i], path, kNames[i]); n != count_)
      throw FormatError::in_file(path, std::string(kNames[i]) + " has " + std::to_string(n) + " elements but events/x has " +
                                           std::to_string(count_));
  if (H5Lexists(file_, "t_offset", H5P_DEFAULT) > 0) {
    const hid_t d = H5Dopen2(file_, "t_offset", H5P_DEFAULT);
    const herr_t rc = d < 0 ? -1 : H5Dread(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, &t_offset_);
    if (d >= 0) H5Dclose(d);
    if (rc < 0) throw FormatError::in_file(path, "t_offset is not a readable integer scalar");
  }
  info_.path = path;
  info_.format = "hdf5 (DSEC)";
  info_.geometry = geometry.value_or(SensorGeometry{640, 480});
  validator_ = EventValidator(path, info_.geometry, reorder_window_us);
}

DsecHdf5Reader::~DsecHdf5Reader() {
  for (const auto d : datasets_)
    if (d >= 0) H5Dclose(d);
  if (file_ >= 0) H5Fclose(file_);
}

bool DsecHdf5Reader::decode_more(EventBuffer& out) {
  if (done_ == count_) return false;
  const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(kBlock, count_ - done_));
  const std::string& path = info_.path;
  read_block(datasets_[0], H5T_NATIVE_UINT16, done_, n, x_.data(), path, kNames[0]);
  read_block(datasets_[1], H5T_NATIVE_UINT16, done_, n, y_.data(), path, kNames[1]);
  read_block(datasets_[2], H5T_NATIVE_INT64, done_, n, t_.data(), path, kNames[2]);
  read_block(datasets_[3], H5T_NATIVE_UINT8, done_, n, p_.data(), path, kNames[3]);
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Event e = make_event(t_offset_ + t_[i], x_[i], y_[i], p_[i]);
    validator_.check_at_index(e, done_ + i);
    out.push_back(e);
  }
  done_ += n;
  return true;
}

}  // namespace imd
