// Paths as configs hold them: absolute and normalised, so a message, a
// record or a lock names the same file whatever the current directory was.
#ifndef INCAL_IO_PATHS_H_
#define INCAL_IO_PATHS_H_

#include <string>

namespace incal {

// A path given on the command line or by a batch (relative to the current
// directory) as a config holds it: absolute and normalised (every --out,
// --set dataset.path and output.dir, the dataset.path a batch sets).
std::string AbsoluteNormalPath(const std::string& path);

// Resolves a path from a config against the config file's folder.
std::string ResolveRelativeTo(const std::string& config_path, const std::string& path);

}  // namespace incal

#endif  // INCAL_IO_PATHS_H_
