// Constant-volume correction: exactness against CGAL, localisation, degenerate cases.
#include <doctest/doctest.h>
