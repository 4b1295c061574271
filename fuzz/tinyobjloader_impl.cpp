// tinyobjloader's parser, compiled with this build's sanitizer and coverage flags in
// place of Debian's prebuilt libtinyobjloader, so that the fuzzer sees inside it.
#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>
