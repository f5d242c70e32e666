#pragma once
// Up-front checks of a command's output paths, before any work starts, so that a long run never
// ends in a refused write and no output ever replaces something that is not a previous result.
// Every command that writes files calls check_output_paths once with all of its outputs and all
// of its inputs. Refused (UsageError, exit 2: choose another path):
//   - an output that exists and is not a regular file (a folder, a device node, a FIFO, a
//     socket; symbolic links are followed, so a link to /dev/null is a device);
//   - an output that is one of the inputs (std::filesystem::equivalent when both exist, the
//     same weakly_canonical path otherwise), or the same path as another output;
// and (IoError, exit 1, as check_writable) an output whose folder is missing or not writable.
#include <filesystem>
#include <string>
#include <vector>

namespace cf {

/// One path of a command. `role` names it in messages ("--out", "--checkpoint", "mesh").
/// `remedy` says what to change; empty: "choose another <role>".
struct CommandPath {
  std::filesystem::path path;
  std::string role;
  std::string remedy;
};

/// Throws on the first refused output (see the file comment), naming the path, its role and,
/// for a collision, the other path's role.
void check_output_paths(const std::vector<CommandPath>& outputs, const std::vector<CommandPath>& inputs);

/// The same checks for an output folder (a study's --out), which may exist: refused (UsageError)
/// when it is one of the inputs or exists as a device node, a FIFO or a socket (links followed);
/// refused (IoError, like a path below a file) when it exists as a regular file, when it exists
/// and is not writable, or when it is missing and its nearest existing ancestor is not a
/// writable folder (the run creates the missing levels).
void check_output_folder(const CommandPath& folder, const std::vector<CommandPath>& inputs);

/// True when `a` and `b` name the same file: filesystem::equivalent when both exist, equal
/// weakly_canonical paths otherwise.
bool same_file(const std::filesystem::path& a, const std::filesystem::path& b);

/// Removes the temporaries "<name>.tmp-<pid>" (host/core/atomic_file.hpp) in `dir` whose
/// writer process no longer exists (kill(pid, 0) fails with ESRCH), e.g. left by a SIGKILL
/// during a write. `stem` non-empty: only those of "<stem>.tmp-<pid>" files. Files of live
/// processes (another run writing) are kept. Returns the number removed.
int remove_stale_temporaries_in(const std::filesystem::path& dir, const std::string& stem = "");

}  // namespace cf
