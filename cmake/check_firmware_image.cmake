# Fails when a linked firmware image references (defined or undefined) a
# symbol that a heap- and exception-free image must not have:
#   cmake -DNM=<arm-none-eabi-nm> -DIMAGE=<image.elf> -P check_firmware_image.cmake
# The symbols: the heap (malloc and friends, newlib's reentrant _r forms,
# _sbrk), operator new/new[] (size_t is unsigned int on ARM: _Znwj, _Znaj,
# and their nothrow/aligned variants share these prefixes), exception
# throwing and allocation, and the C++ runtime's catch and personality
# routine. Used after the link of every board image
# (tests/embedded/firmware) and on the downstream firmware projects
# (tests/firmware_consumers).
if(NOT NM OR NOT IMAGE)
  message(FATAL_ERROR "usage: cmake -DNM=<nm> -DIMAGE=<image.elf> -P check_firmware_image.cmake")
endif()
execute_process(COMMAND ${NM} ${IMAGE} OUTPUT_VARIABLE _symbols ERROR_VARIABLE _error RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "check_firmware_image: ${NM} ${IMAGE} failed: ${_error}")
endif()
set(_forbidden "^(malloc|_malloc_r|calloc|_calloc_r|realloc|_realloc_r|free|_free_r|_sbrk|_sbrk_r|_Znwj.*|_Znaj.*|__cxa_throw|__cxa_allocate_exception|__cxa_begin_catch|__gxx_personality_v0)$")
string(REPLACE "\n" ";" _lines "${_symbols}")
set(_bad "")
foreach(_line IN LISTS _lines)
  string(REGEX MATCH "[^ ]+$" _name "${_line}")
  if(_name MATCHES "${_forbidden}")
    list(APPEND _bad ${_name})
  endif()
endforeach()
get_filename_component(_image_name ${IMAGE} NAME)
if(_bad)
  list(REMOVE_DUPLICATES _bad)
  list(JOIN _bad ", " _bad)
  message(FATAL_ERROR "${_image_name} references forbidden symbols (heap, operator new or exceptions): ${_bad}")
endif()
message(STATUS "${_image_name}: no heap, operator new or exception symbols")
