#pragma once
// Writing a whole buffer to a file descriptor: write(2) again after a short write or EINTR.
// The one loop under the results' atomic files, the run journal and an isolated run's pipe.
#include <string_view>

namespace seatbench::io {

// 0 once every byte of `bytes` is written to `fd`, else the errno of the write that failed
// (ENOSPC for a full disk; EIO when write returned 0)
int WriteFully(int fd, std::string_view bytes);

}  // namespace seatbench::io
