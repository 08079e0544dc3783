// The locus plotting library: figures (figure.hpp) and their rendering (render.hpp).
#pragma once

#include "locus/plots/axis_limits.hpp"
#include "locus/plots/figure.hpp"
#include "locus/plots/render.hpp"
#include "locus/plots/root_locus_views.hpp"
