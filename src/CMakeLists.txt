# Compiled parts of fingersmc. Each area adds its own targets here and
# appends them to FINGERSMC_EXPORT_TARGETS (set with PARENT_SCOPE).
foreach(area IN ITEMS io c sim pil)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
set(FINGERSMC_EXPORT_TARGETS ${FINGERSMC_EXPORT_TARGETS} PARENT_SCOPE)
