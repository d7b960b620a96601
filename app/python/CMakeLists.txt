# The Python module `triaxlab` (pybind11 from Debian: pybind11-dev, python3-dev; numpy at run time).
pybind11_add_module(triaxlab_python triaxlab_module.cpp)
set_target_properties(triaxlab_python PROPERTIES OUTPUT_NAME triaxlab LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(triaxlab_python PRIVATE triaxlab_io)
# Installed into PREFIX/lib/python3.X/site-packages: where python3 finds it for the user's
# prefix ~/.local; other prefixes need that folder on PYTHONPATH (docs/python.md).
install(TARGETS triaxlab_python LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages)
