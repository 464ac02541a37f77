# A separate project that uses an installed boximprint, as an integrator's build would.
cmake_minimum_required(VERSION 3.22)
project(boximprint_consumer LANGUAGES C)

find_package(boximprint 0.1 REQUIRED)

add_executable(consumer_shared main.c)
target_link_libraries(consumer_shared PRIVATE boximprint::boximprint)

add_executable(consumer_static main.c)
target_link_libraries(consumer_static PRIVATE boximprint::boximprint_static)

foreach(t consumer_shared consumer_static)
  set_target_properties(${t} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
  target_compile_options(${t} PRIVATE -Wall -Wextra -Werror -pedantic)
endforeach()
