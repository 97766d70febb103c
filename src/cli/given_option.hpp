#pragma once
// Whether an option was given on a subcommand's line: a preset sets what was not.

#include <CLI/CLI.hpp>

namespace imd::cli {

// `name` is the option's first long name, e.g. "--radius".
inline bool given(const CLI::App* sub, const char* name) { return sub && sub->count(name) > 0; }

}  // namespace imd::cli
