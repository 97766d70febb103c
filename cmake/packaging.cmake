# `cpack -G DEB` in the build folder: one Debian package, imd, of everything `cmake --install`
# installs (the program, the Python package, the libraries, headers and CMake and pkg-config
# files), under /usr. Like `cmake --install`, cpack packages the build as it is (install.cmake):
# build first.
set(CPACK_PACKAGE_NAME imd)
set(CPACK_PACKAGE_VENDOR "imd maintainers")
set(CPACK_PACKAGE_CONTACT "imd maintainers <maintainers@users.noreply.imd.example>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "independent motion detection for event cameras on moving robots")
set(CPACK_PACKAGE_DESCRIPTION
    "imd labels the events of an event camera on a moving robot that move by themselves, and tracks the moving objects: Harris corners on Vulkan or the CPU, corner flow, an ego-motion model learnt from the robot's joint velocities and a Mahalanobis test. The package holds the imd program, the Python package imd, and the C++ libraries with their headers, CMake package (find_package(imd)) and pkg-config file (imd.pc).")
set(CPACK_PACKAGE_INSTALL_DIRECTORY imd)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES OFF)

set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# The shared libraries the program and the Python module link, from dpkg-shlibdeps (dpkg-dev);
# the Python package's interpreter and numpy; the -dev packages that find_package(imd) and
# imd.pc need for the static libraries and headers, as recommendations; gnuplot draws imd eval's
# figures.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
math(EXPR IMD_NEXT_PYTHON_MINOR "${Python_VERSION_MINOR} + 1")
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "python3 (>= ${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}), python3 (<< ${Python_VERSION_MAJOR}.${IMD_NEXT_PYTHON_MINOR}), python3-numpy")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS
    "mesa-vulkan-drivers, gnuplot-nox, libeigen3-dev, nlohmann-json3-dev, libvulkan-dev, libhdf5-dev, libpng-dev, liblz4-dev, libzstd-dev, libsqlite3-dev, libbz2-dev, libsvm-dev, libssl-dev, pkg-config")
include(CPack)
