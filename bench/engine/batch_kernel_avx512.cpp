// the batch kernel compiled for AVX-512 (8 doubles per register; see CMakeLists.txt)
#include "bench/engine/batch_kernel_impl.hpp"

namespace seatbench::bench::batch {

namespace {
struct Isa {};  // this translation unit's copies of the kernel (batch_kernel_impl.hpp)
template <int W>
using K = detail::Kernel<W, Isa>;
}  // namespace

const Kernel kAvx512Kernel{"avx512", 8, K<4>::Integrate, K<8>::Integrate, K<kLanes>::Integrate, K<kLanes>::TanhOf};

}  // namespace seatbench::bench::batch
