#pragma once
// Whether the test binary (and so the seatbench it runs) is built with AddressSanitizer
// (`./dev.sh asan`): the tests that run much data there run less of it (the same code, a
// shorter record), and those that check what ASan changes (mlockall) skip that check.
namespace seatbench::testing {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif
#else
inline constexpr bool kSanitized = false;
#endif

}  // namespace seatbench::testing
