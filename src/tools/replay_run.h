#pragma once
// replay_bag's command line and run, callable from tests (no process, no roscore).
#include <ostream>
#include <string>
#include <vector>

namespace cotton_rover {
namespace replay {

/// Run replay_bag with `args` (argv without the program name); the report goes to `out`,
/// errors to `err`.  Returns the exit code: 0 done, 1 bad config / model / output file,
/// 2 usage, unreadable bag or missing topic, or a stack not implemented.
int runReplay(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

/// The bag files of the arguments: a file as given, a run directory as its run_N.bag splits in
/// split order (an unfinished run_N.bag.active is skipped with a warning).  False with a
/// message naming the path when one does not exist or a directory has no split.
bool expandBagArguments(const std::vector<std::string>& args, std::vector<std::string>& bags,
                        std::string& error, std::ostream& warn);

}  // namespace replay
}  // namespace cotton_rover
