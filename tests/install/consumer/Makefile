# The same consumer built as a course's Makefile would build it: no CMake, the
# installed raycaster found through pkg-config alone (PKG_CONFIG_PATH names the
# prefix's lib/pkgconfig when it is not a system one). SRC: this folder.
SRC ?= .
CXX ?= c++

# CXXFLAGS and LDFLAGS come from the environment, as in any Makefile (the
# sanitizer test presets set them, so that the consumer links the same runtime).
raycaster_consumer_pc: $(SRC)/main.cpp
	$(CXX) $(CXXFLAGS) $(SRC)/main.cpp $$(pkg-config --cflags --libs raycaster) $(LDFLAGS) -o $@
