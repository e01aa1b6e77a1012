// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPackVoxelColors.h"

#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkSMPTools.h"
#include "vtkScalarsToColors.h"
#include "vtkUnsignedIntArray.h"

#include <algorithm>
#include <cmath>
#include <vector>

vtkStandardNewMacro(vtkPackVoxelColors);
vtkCxxSetObjectMacro(vtkPackVoxelColors, ColorMap, vtkScalarsToColors);
vtkCxxSetObjectMacro(vtkPackVoxelColors, OpacityFunction, vtkPiecewiseFunction);

//------------------------------------------------------------------------------
vtkPackVoxelColors::vtkPackVoxelColors()
{
  this->SetOutputArrayName("PackedRGBA");
  this->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, vtkDataSetAttributes::SCALARS);
}

//------------------------------------------------------------------------------
vtkPackVoxelColors::~vtkPackVoxelColors()
{
  this->SetColorMap(nullptr);
  this->SetOpacityFunction(nullptr);
  this->SetOutputArrayName(nullptr);
}

//------------------------------------------------------------------------------
vtkMTimeType vtkPackVoxelColors::GetMTime()
{
  vtkMTimeType t = this->Superclass::GetMTime();
  if (this->ColorMap)
  {
    t = std::max(t, this->ColorMap->GetMTime());
  }
  if (this->OpacityFunction)
  {
    t = std::max(t, this->OpacityFunction->GetMTime());
  }
  return t;
}

namespace
{
unsigned int Channel(double v)
{
  if (!(v > 0))
  {
    return 0;
  }
  return v >= 1 ? 255u : static_cast<unsigned int>(std::lround(255.0 * v));
}
} // namespace

//------------------------------------------------------------------------------
int vtkPackVoxelColors::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkImageData* input = vtkImageData::GetData(inputVector[0]);
  vtkImageData* output = vtkImageData::GetData(outputVector);
  if (!input || !output)
  {
    vtkErrorMacro("needs vtkImageData input");
    return 0;
  }
  output->ShallowCopy(input);
  if (!this->ColorMap)
  {
    vtkErrorMacro("no colour map set");
    return 0;
  }
  int association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  vtkDataArray* scalars = this->GetInputArrayToProcess(0, inputVector, association);
  if (!scalars)
  {
    vtkErrorMacro("no scalars to pack");
    return 0;
  }
  const vtkIdType n = scalars->GetNumberOfTuples();
  vtkNew<vtkUnsignedIntArray> packed;
  packed->SetName(this->OutputArrayName ? this->OutputArrayName : "PackedRGBA");
  packed->SetNumberOfTuples(n);

  // Tables over the array's range make the per-voxel work a lookup; the functions are sampled
  // finely enough (4096 entries) that no voxel's colour moves by more than rounding.
  double range[2];
  scalars->GetRange(range, 0);
  const int size = 4096;
  std::vector<double> rgb(3 * size), alpha(size, 1.0);
  const double span = range[1] > range[0] ? range[1] - range[0] : 0.0;
  for (int i = 0; i < size; ++i)
  {
    const double s = range[0] + span * i / (size - 1);
    this->ColorMap->GetColor(s, &rgb[3 * i]);
    if (this->OpacityFunction)
    {
      alpha[i] = this->OpacityFunction->GetValue(s);
    }
  }
  const bool exact = span == 0.0;
  vtkSMPTools::For(0, n,
    [&](vtkIdType begin, vtkIdType end)
    {
      for (vtkIdType i = begin; i < end; ++i)
      {
        const double s = scalars->GetComponent(i, 0);
        unsigned int word = 0;
        if (s == s)
        {
          double c[3], a;
          if (exact)
          {
            // Constant field: one colour; evaluated once per voxel is fine (no table to index).
            c[0] = rgb[0];
            c[1] = rgb[1];
            c[2] = rgb[2];
            a = alpha[0];
          }
          else
          {
            const double x = std::min(std::max((s - range[0]) / span, 0.0), 1.0) * (size - 1);
            const int k = std::min(int(x), size - 2);
            const double w = x - k;
            for (int q = 0; q < 3; ++q)
            {
              c[q] = rgb[3 * k + q] + w * (rgb[3 * (k + 1) + q] - rgb[3 * k + q]);
            }
            a = alpha[k] + w * (alpha[k + 1] - alpha[k]);
          }
          const unsigned int A = Channel(a);
          if (A > 0)
          {
            word = Channel(c[0]) | Channel(c[1]) << 8 | Channel(c[2]) << 16 | A << 24;
          }
        }
        packed->SetValue(i, word);
      }
    });
  vtkDataSetAttributes* attributes = association == vtkDataObject::FIELD_ASSOCIATION_CELLS
    ? static_cast<vtkDataSetAttributes*>(output->GetCellData())
    : static_cast<vtkDataSetAttributes*>(output->GetPointData());
  attributes->AddArray(packed);
  attributes->SetActiveScalars(packed->GetName());
  return 1;
}

//------------------------------------------------------------------------------
void vtkPackVoxelColors::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ColorMap: " << this->ColorMap << "\n";
  os << indent << "OpacityFunction: " << this->OpacityFunction << "\n";
  os << indent << "OutputArrayName: " << (this->OutputArrayName ? this->OutputArrayName : "")
     << "\n";
}
