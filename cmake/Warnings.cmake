# An interface target that carries the project's warning flags; link it privately.
add_library(vkmarch_warnings INTERFACE)
target_compile_options(vkmarch_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
  -Wno-missing-field-initializers -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough
  $<$<BOOL:${VKMARCH_WERROR}>:-Werror>)
