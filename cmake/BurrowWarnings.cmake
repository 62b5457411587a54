# Warning flags applied to every burrow target through burrow_set_warnings().
add_library(burrow_warnings INTERFACE)
target_compile_options(burrow_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
    -Wcast-align -Woverloaded-virtual -Wnull-dereference -Wimplicit-fallthrough>
  $<$<AND:$<CXX_COMPILER_ID:GNU,Clang>,$<BOOL:${BURROW_WERROR}>>:-Werror>)
install(TARGETS burrow_warnings EXPORT burrowTargets)
