cmake_minimum_required(VERSION 3.25)
project(my_blocks LANGUAGES CXX)
find_package(piezosim REQUIRED)
piezosim_add_plugin(my_blocks first_order_creep.cpp)
