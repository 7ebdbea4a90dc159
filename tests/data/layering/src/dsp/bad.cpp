// A dsp source that reaches up into the store: the layering test must refuse it.
#include "trackwave/dsp/fft.hpp"
#include "trackwave/store/database.hpp"
