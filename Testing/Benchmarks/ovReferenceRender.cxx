// SPDX-License-Identifier: BSD-3-Clause
// The float64 reference image (Testing/Reference/ovReference.h) of a scene that benchmark.py
// describes, in the exact ray geometry of a VTK camera. Not a test; it shares no sampling or
// compositing code with the kernel.
//
// Usage: ovReferenceRender <spec.txt> <out.f64> [threads]
// spec.txt, one keyword per line:
//   dims nx ny nz          point counts (cells: cell counts)
//   spacing dx dy dz
//   origin ox oy oz        first point (cells: corner of the first cell)
//   cells 0|1
//   unit u                 ScalarOpacityUnitDistance, world units
//   step d                 reference substep, world units
//   size w h               image size in pixels
//   matrix m00 m01 ... m33 world -> clip, row-major (vtkCamera's composite projection)
//   values path            float64 per point (or cell), x fastest
//   colors path            instead of values: 4 float64 per cell (r, g, b, opacity per unit)
//   node v r g b a         transfer-function node (repeated; sorted by v)
// Output: w * h * 4 float64, premultiplied RGBA, row 0 at the bottom.
#include "ovReference.h"

#include <omp.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

namespace
{

bool ReadDoubles(const std::string& path, std::size_t count, double* out)
{
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f)
  {
    return false;
  }
  const std::size_t got = std::fread(out, sizeof(double), count, f);
  std::fclose(f);
  return got == count;
}

} // namespace

int main(int argc, char** argv)
{
  if (argc < 3)
  {
    std::cerr << "usage: ovReferenceRender spec.txt out.f64 [threads]\n";
    return 2;
  }
  ovref::Scene s;
  ov::Mat4 m{};
  int width = 0, height = 0;
  double step = 0.0625;
  std::string values, colors;
  std::ifstream spec(argv[1]);
  std::string line;
  while (std::getline(spec, line))
  {
    std::istringstream in(line);
    std::string key;
    in >> key;
    if (key == "dims")
      in >> s.dims[0] >> s.dims[1] >> s.dims[2];
    else if (key == "spacing")
      in >> s.spacing[0] >> s.spacing[1] >> s.spacing[2];
    else if (key == "origin")
      in >> s.origin[0] >> s.origin[1] >> s.origin[2];
    else if (key == "cells")
      in >> s.cells;
    else if (key == "unit")
      in >> s.unitDistance;
    else if (key == "step")
      in >> step;
    else if (key == "size")
      in >> width >> height;
    else if (key == "matrix")
      for (double& v : m)
        in >> v;
    else if (key == "values")
      in >> values;
    else if (key == "colors")
      in >> colors;
    else if (key == "node")
    {
      ovref::Node n;
      for (double& v : n)
        in >> v;
      s.tf.push_back(n);
    }
  }
  const std::size_t count = std::size_t(s.dims[0] * s.dims[1] * s.dims[2]);
  if (width <= 0 || height <= 0 || count == 0 || !(step > 0))
  {
    std::cerr << "ovReferenceRender: incomplete spec " << argv[1] << "\n";
    return 2;
  }
  if (!colors.empty())
  {
    s.cells = true;
    s.colors.resize(count);
    if (!ReadDoubles(colors, 4 * count, s.colors[0].data()))
    {
      std::cerr << "ovReferenceRender: cannot read " << colors << "\n";
      return 2;
    }
  }
  else
  {
    s.values.resize(count);
    if (!ReadDoubles(values, count, s.values.data()))
    {
      std::cerr << "ovReferenceRender: cannot read " << values << "\n";
      return 2;
    }
  }
  if (argc > 3 && std::atoi(argv[3]) > 0)
  {
    omp_set_num_threads(std::atoi(argv[3]));
  }
  std::vector<double> img(4 * std::size_t(width) * std::size_t(height), 0.0);
  // Rows in chunks of 4, dynamically: cost varies a lot between rows.
#pragma omp parallel for schedule(dynamic, 1)
  for (int y = 0; y < height; y += 4)
  {
    ovref::RenderRows(s, m, width, height, step, y, std::min(height, y + 4), img);
  }
  std::FILE* f = std::fopen(argv[2], "wb");
  if (!f || std::fwrite(img.data(), sizeof(double), img.size(), f) != img.size())
  {
    std::cerr << "ovReferenceRender: cannot write " << argv[2] << "\n";
    return 1;
  }
  std::fclose(f);
  return 0;
}
