// Every kind of bad input is an InputError naming the file, field and problem.
#include <doctest/doctest.h>

#include "test_support.h"
#include "volskin/gltf_reader.h"
