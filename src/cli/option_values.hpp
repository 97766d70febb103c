#pragma once
// Every value on a command line checked where it is parsed, its option named in the refusal
// ("--distance: must be a number within [0.5, 1000] px, got 1e-300"): each number has a range
// that keeps what follows finite and its memory bounded (a grid step, a window or a count that
// would make an absurd vector is refused, as are NaN and infinities), and no option takes an
// empty value. The Python keywords run the same checks (python/bindings/keywords.hpp).

#include <cstdint>
#include <initializer_list>
#include <string>

#include <CLI/CLI.hpp>

namespace imd::cli {

// A number within [lo, hi]; `unit` ("px", "s") is shown in the help and the refusal.
CLI::Validator number_within(double lo, double hi, const std::string& unit = "");
// A whole number within [lo, hi] (a count, a size, an id).
CLI::Validator integer_within(double lo, double hi);
// A whole number among `values` (e.g. a Sobel size, 3 or 5).
CLI::Validator integer_among(std::initializer_list<long long> values);
// A duration as parse_duration_us reads it ("250ms", "1.5s", a bare number of us) within
// [lo_us, hi_us]; the option's type in the help becomes DURATION.
CLI::Validator duration_within(std::int64_t lo_us, std::int64_t hi_us);
// Adds --name for a duration kept as text (parsed by the command), checked by duration_within.
CLI::Option* add_duration_option(CLI::App& sub, const std::string& name, std::string& text, const std::string& help,
                                 std::int64_t lo_us, std::int64_t hi_us);

// Run once every option of `app` and of its subcommands is defined: refuses an empty value on
// each option that takes one, and throws std::logic_error naming a numeric option defined
// without one of the ranges above, so that none can be added unchecked.
void check_option_values(CLI::App& app);

// What `option`'s checks say of `value`: "" when it passes, else the refusal without the name.
std::string option_value_refusal(CLI::Option& option, std::string value);

}  // namespace imd::cli
