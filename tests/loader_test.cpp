// Loader features against the documented answers in testdata/README.md.
#include <doctest/doctest.h>

#include "test_support.h"
#include "volskin/gltf_reader.h"
