// Writing files so that a reader never sees half of one (run directories, bench tables, plot
// data). Low layer (src/sys): includes nothing of basereact but core/errors.h.
#ifndef BASEREACT_SYS_FILES_H_
#define BASEREACT_SYS_FILES_H_

#include <filesystem>
#include <string>

namespace basereact {

// Writes `text` to `path` atomically: a temporary file PATH.tmp, then a rename over `path`.
// Throws RunError when the write fails.
// \param[in] path the file to write (its directory must exist)
// \param[in] text its whole contents
void WriteFileAtomically(const std::filesystem::path& path, const std::string& text);

}  // namespace basereact

#endif  // BASEREACT_SYS_FILES_H_
