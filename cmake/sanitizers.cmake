# sanitizers.cmake: ASan + UBSan for every target when GYRORTS_SANITIZE=ON.
if(GYRORTS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
