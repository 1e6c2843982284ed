# The player: GLFW + OpenGL 3.3 core, stb_image, stb_easy_font (the HUD)
# and giflib (--gif). GL entry points are loaded at run time through
# glfwGetProcAddress (skv_gl.c), so only GLFW links to libGL;
# <GL/glcorearb.h> provides the types.
pkg_check_modules(GLFW3 REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(GIF REQUIRED IMPORTED_TARGET libgif)
if(NOT TARGET PkgConfig::STB)
  pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
endif()
find_path(SKV_GLCOREARB_DIR GL/glcorearb.h REQUIRED)

# Everything but main(): keys and frames, camera, GIF writer and palette,
# GL loader, headless modes, HUD, options, renderer, scene, shaders, text.
add_library(skv STATIC
  skv_app.c
  skv_camera.c
  skv_gif.c
  skv_gl.c
  skv_headless.c
  skv_hud.c
  skv_options.c
  skv_palette.c
  skv_render.c
  skv_scene.c
  skv_shaders.c
  skv_text.c)
target_include_directories(skv PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${SKV_GLCOREARB_DIR})
# GLFW for its key codes (skv_app.c) and the window (skv_main.c).
target_link_libraries(skv PUBLIC skr PkgConfig::STB PkgConfig::GLFW3 PkgConfig::GIF m)
skelconv_warnings(skv)

add_executable(player skv_main.c)
target_link_libraries(player PRIVATE skv)
skelconv_warnings(player)
