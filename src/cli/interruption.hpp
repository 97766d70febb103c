#pragma once
// Clean interruption of every command: SIGINT and SIGTERM remove the temporaries the command
// made (see io/temporary_files.hpp), leave its finished outputs as they are, and exit 130 or
// 143 (128 + the signal, as shells report it); a second signal while that runs exits at once.
// Writing past a file-size limit fails as a write error instead of killing the process.

namespace imd::cli {

// Call first in main, before any thread starts: the signals are blocked in every thread and
// taken by one that waits for them.
void handle_interruptions();

}  // namespace imd::cli
