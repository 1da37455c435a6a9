#pragma once
// Controller plug-ins: shared libraries written against include/seatbench_plugin.h, loaded at
// run time (`--plugin PATH.so`), each of their laws registered like a built-in one.
#include <string>
#include <vector>

namespace seatbench::controllers {

// loads the plug-in at `path` (once per process: loading the same file again returns its
// names) and registers each of its laws; returns their names. Throws std::invalid_argument
// naming the file and what is wrong: no such file, not a loadable library, a missing symbol,
// another ABI version, a law without a name or function, bad declarations, a name taken.
std::vector<std::string> LoadPlugin(const std::string& path);

}  // namespace seatbench::controllers
