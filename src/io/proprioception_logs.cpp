#include "io/proprioception_logs.hpp"

#include <cmath>
#include <cstdio>

#include "io/atomic_output.hpp"
#include "io/format_error.hpp"
#include "io/line_reader.hpp"
#include "io/quoted_input.hpp"

namespace imd {

namespace {

constexpr std::size_t kMaxColumns = 64;

// Parses one line into a time and the numbers after it; throws naming the line.
std::size_t parse_row(LineReader& lines, std::string_view line, std::int64_t& t, double* values) {
  std::string_view f[kMaxColumns];
  const std::size_t n = split_fields(line, f, kMaxColumns);
  if (n < 2 || n > kMaxColumns)
    throw FormatError::at_line(lines.path(), lines.line_number(), "expected `t_us value...` with 1 to 63 values");
  if (!parse_int(f[0], t))
    throw FormatError::at_line(lines.path(), lines.line_number(), "time " + quote_input(f[0]) + " is not integer microseconds");
  for (std::size_t i = 1; i < n; ++i) {
    if (!parse_double(f[i], values[i - 1]))
      throw FormatError::at_line(lines.path(), lines.line_number(), "field " + std::to_string(i + 1) + " " + quote_input(f[i]) + " is not a number");
    // A NaN or an infinity would pass through the velocity estimate into every prediction.
    if (!std::isfinite(values[i - 1]))
      throw FormatError::at_line(lines.path(), lines.line_number(), "field " + std::to_string(i + 1) + " " + quote_input(f[i]) + " is not a finite number");
  }
  return n - 1;
}

// Strictly increasing: the velocity estimator differentiates positions over time, and a
// repeated time has no velocity.
void check_time(LineReader& lines, std::int64_t t, std::int64_t& last) {
  if (t < last)
    throw FormatError::at_line(lines.path(), lines.line_number(),
                               "time goes back from " + std::to_string(last) + " to " + std::to_string(t) + " us");
  if (t == last)
    throw FormatError::at_line(lines.path(), lines.line_number(), "time " + std::to_string(t) + " us repeats the previous sample's");
  last = t;
}

}  // namespace

std::vector<JointSample> read_joint_log(const std::string& path) {
  LineReader lines(path);
  std::vector<JointSample> samples;
  std::string_view line;
  double values[kMaxColumns];
  std::int64_t last = INT64_MIN;
  while (lines.next(line)) {
    if (is_comment_or_blank(line)) continue;
    JointSample s;
    const std::size_t n = parse_row(lines, line, s.t, values);
    if (!samples.empty() && n != samples.front().q.size())
      throw FormatError::at_line(path, lines.line_number(), "has " + std::to_string(n) + " joints, earlier lines " +
                                                                std::to_string(samples.front().q.size()));
    check_time(lines, s.t, last);
    s.q.assign(values, values + n);
    samples.push_back(std::move(s));
  }
  if (samples.empty()) throw FormatError::in_file(path, "no joint samples (expected lines `t_us q0 ... qN`)");
  return samples;
}

std::vector<ImuSample> read_imu_log(const std::string& path) {
  LineReader lines(path);
  std::vector<ImuSample> samples;
  std::string_view line;
  double v[kMaxColumns];
  std::int64_t last = INT64_MIN;
  std::size_t columns = 0;
  while (lines.next(line)) {
    if (is_comment_or_blank(line)) continue;
    ImuSample s;
    const std::size_t n = parse_row(lines, line, s.t, v);
    if (columns == 0) columns = n;
    if (n != columns || (n != 3 && n != 4 && n != 10))
      throw FormatError::at_line(path, lines.line_number(),
                                 "expected `t gx gy gz`, `t_unix t gx gy gz` or `t temp ax ay az gx gy gz mx my mz` on every line");
    const auto f = [&](std::size_t i) { return static_cast<float>(v[i]); };
    if (n == 3) {
      s.gyroscope = {f(0), f(1), f(2)};
    } else if (n == 4) {
      s.t = static_cast<std::int64_t>(v[0]);
      if (static_cast<double>(s.t) != v[0])
        throw FormatError::at_line(path, lines.line_number(), "second column (the events' clock) is not integer microseconds");
      s.gyroscope = {f(1), f(2), f(3)};
    } else {
      s.temperature = f(0);
      s.accelerometer = {f(1), f(2), f(3)};
      s.gyroscope = {f(4), f(5), f(6)};
      s.magnetometer = {f(7), f(8), f(9)};
    }
    check_time(lines, s.t, last);
    samples.push_back(s);
  }
  if (samples.empty()) throw FormatError::in_file(path, "no IMU samples");
  return samples;
}

void write_joint_log(const std::string& path, const std::vector<JointSample>& samples) {
  std::string text = "# t_us q0 ... qN (degrees)\n";
  char buf[32];
  for (const JointSample& s : samples) {
    text += std::to_string(s.t);
    for (const double q : s.q) {
      const int n = std::snprintf(buf, sizeof buf, " %.6f", q + 0.0);  // + 0.0: no "-0.000000"
      text.append(buf, static_cast<std::size_t>(n));
    }
    text += '\n';
  }
  write_file_atomically(path, text);
}

void write_imu_log(const std::string& path, const std::vector<ImuSample>& samples) {
  AtomicOutput out(path);
  out.write("# t_us temp_C ax ay az [g] gx gy gz [deg/s] mx my mz [uT]\n");
  char buf[256];
  for (const ImuSample& s : samples) {
    const int n = std::snprintf(buf, sizeof buf, "%lld %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g\n",
                                static_cast<long long>(s.t), s.temperature, s.accelerometer[0], s.accelerometer[1],
                                s.accelerometer[2], s.gyroscope[0], s.gyroscope[1], s.gyroscope[2], s.magnetometer[0],
                                s.magnetometer[1], s.magnetometer[2]);
    out.write(std::string(buf, static_cast<std::size_t>(n)));
  }
  out.commit();
}

}  // namespace imd
