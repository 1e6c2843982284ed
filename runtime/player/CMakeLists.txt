# The player: GLFW + OpenGL 3.3 core, stb_image. GL entry points are loaded
# at run time through glfwGetProcAddress (skv_gl.c), so only GLFW links to
# libGL; <GL/glcorearb.h> provides the types.
pkg_check_modules(GLFW3 REQUIRED IMPORTED_TARGET glfw3)
if(NOT TARGET PkgConfig::STB)
  pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
endif()
find_path(SKV_GLCOREARB_DIR GL/glcorearb.h REQUIRED)

# Everything but main(): camera, GL loader, renderer, scene, shaders.
add_library(skv STATIC
  skv_camera.c
  skv_gl.c
  skv_render.c
  skv_scene.c
  skv_shaders.c)
target_include_directories(skv PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${SKV_GLCOREARB_DIR})
target_link_libraries(skv PUBLIC skr PkgConfig::STB m)
skelconv_warnings(skv)

add_executable(player skv_main.c)
target_link_libraries(player PRIVATE skv PkgConfig::GLFW3)
skelconv_warnings(player)
