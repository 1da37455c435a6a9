// the batch kernel compiled for SSE2 (2 doubles per register; see CMakeLists.txt)
#include "bench/engine/batch_kernel_impl.hpp"

namespace seatbench::bench::batch {

namespace {
struct Isa {};  // this translation unit's copies of the kernel (batch_kernel_impl.hpp)
template <int W>
using K = detail::Kernel<W, Isa>;
}  // namespace

const Kernel kSse2Kernel{"sse2", 2, K<4>::Integrate, K<8>::Integrate, K<kLanes>::Integrate, K<kLanes>::TanhOf};

}  // namespace seatbench::bench::batch
