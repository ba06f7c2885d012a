# Every sub-folder with a CMakeLists.txt is one component; adding one needs no edit here.
file(GLOB children LIST_DIRECTORIES true RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}" "${CMAKE_CURRENT_SOURCE_DIR}/*")
list(SORT children)
foreach(child IN LISTS children)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt")
    # Each app's build folder is <child>.build so that the executable itself can be <build>/apps/<child>.
    add_subdirectory(${child} "${CMAKE_CURRENT_BINARY_DIR}/${child}.build")
  endif()
endforeach()
