# The example plug-in: one C file against include/seatbench_plugin.h and nothing else of
# seatbench (what `cc -shared -fPIC -I include linear_damper_plugin.c` builds by hand).
add_library(linear_damper_plugin MODULE linear_damper_plugin.c)
set_target_properties(linear_damper_plugin PROPERTIES PREFIX "" C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_include_directories(linear_damper_plugin PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_compile_options(linear_damper_plugin PRIVATE -Wall -Wextra -Wpedantic $<$<BOOL:${SEATBENCH_WERROR}>:-Werror>)
