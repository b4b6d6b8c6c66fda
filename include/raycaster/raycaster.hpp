// raycaster: lights a 2D scene with point lights, reproducing the course model
// bit for bit.
//
// The image contract. An image is width x height pixels of 8-bit RGB, stored
// row-major from the top-left pixel (0, 0): x grows to the right, y downwards. A
// scene pixel is an obstacle when red + green + blue < 10; obstacles render black
// and block light. Lights sit on pixels; a light of colour c and strength s adds
// c * exp(-d^2 / s) to every pixel it can see, where d is the distance between
// the two pixels.
//
// The three entry points (render.hpp) give identical images:
//   raycast_sequential(scene, lights)
//   raycast_parallel_lights(scene, lights, max_threads)   pthreads over lights
//   raycast_parallel_columns(scene, lights, max_threads)  pthreads over columns
// and render(scene, lights, options) picks one from RenderOptions.
//
// The model, exactly (each step is the course's, floating point included):
//  1. Obstacle: r + g + b < 10.
//  2. Contribution at integer d^2: k = float(exp(-d^2 / strength)); each channel
//     min(float(c) * k, 255) truncated to 8 bits.                   (color.hpp)
//  3. Contributions add per channel, saturating at 255.              (color.hpp)
//  4. Final channel: v = (i / 255f) * s / 255f in float, clamped to [0, 1],
//     output = truncation of 255 * v.                                (color.hpp)
//  5. Obstacles are black; a light's own pixel, when open, is lit by it.
//  6-8. Visibility is the course's walk from the light's pixel corner towards the
//     receiver, which stops as soon as it enters the 3x3 block around the
//     receiver.                                                       (walk.hpp)
//  9. Pixel = rule 4 applied to the rule-3 sum of the lights that see it.
//
// Two consequences are the course's and kept on purpose: shadows sit half a pixel
// off the centre-to-centre line (differently per quadrant), and an obstacle next
// to the receiver never blocks, so a 1-pixel wall does not shadow the pixel right
// behind it.
#pragma once

#include "raycaster/color.hpp"
#include "raycaster/image.hpp"
#include "raycaster/light.hpp"
#include "raycaster/png.hpp"
#include "raycaster/render.hpp"
#include "raycaster/walk.hpp"
