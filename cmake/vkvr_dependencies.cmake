# The packages vkvr's libraries link (Debian's, scripts/setup.sh). Included by
# the top-level project and by python/ when it links an existing build's
# libraries (vkvr-targets.cmake names these imported targets).
find_package(PkgConfig REQUIRED)
find_package(Vulkan REQUIRED)
find_package(glm REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(nlohmann_json 3 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(CERF REQUIRED IMPORTED_TARGET libcerf)
