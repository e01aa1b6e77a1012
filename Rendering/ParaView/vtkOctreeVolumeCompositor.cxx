// SPDX-License-Identifier: BSD-3-Clause
#include "vtkOctreeVolumeCompositor.h"

#include "vtkCameraPass.h"
#include "vtkCommand.h"
#include "vtkCommunicator.h"
#include "vtkFloatArray.h"
#include "vtkIceTCompositePass.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkOctreeVolumeMapper.h"
#include "vtkPVLogger.h"
#include "vtkPVRenderView.h"
#include "vtkProcessModule.h"
#include "vtkRenderer.h"
#include "vtkSynchronizedRenderers.h"
#include "vtkTimerLog.h"
#include "vtkUnsignedCharArray.h"
#include "vtkVolume.h"

#include "ovLayers.h" // the kernel's ordered per-pixel compositing

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

vtkStandardNewMacro(vtkOctreeVolumeCompositor);

namespace
{
// Observer priorities relative to the synchronized renderers' (0): the start observer runs after
// theirs (camera, viewport and image reduction factor broadcast), the first end observer before
// theirs (IceT's composite not yet captured or sent), the second after (pvbatch: pushed, FXAA
// applied).
constexpr float AfterSynchronizers = -1.0f;
constexpr float BeforeSynchronizers = 1.0f;

// Floats per pixel of a layer: premultiplied RGBA and the depth of the first contribution; in the
// intensity projections also the extreme scalar in two parts.
constexpr int LayerFloats = 5;
constexpr int IntensityLayerFloats = 7;

// The header each rank gathers to the root: layer x0, y0, width, height, cast width, height,
// floats per pixel.
constexpr int HeaderInts = 7;

bool IsProjection(int blendMode)
{
  return blendMode == vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND ||
    blendMode == vtkVolumeMapper::MINIMUM_INTENSITY_BLEND;
}

// The kernel's view of a gathered layer (RGBA and depth interleaved, l.floats per pixel).
ov::ImageLayer KernelView(const vtkOctreeVolumeCompositor::Layer& l)
{
  ov::ImageLayer v;
  v.x0 = l.x0;
  v.y0 = l.y0;
  v.width = l.width;
  v.height = l.height;
  v.rgba = l.pixels;
  v.rgbaStride = std::size_t(l.floats);
  v.depth = l.pixels + 4;
  v.depthStride = std::size_t(l.floats);
  v.order = l.rank;
  return v;
}
} // namespace

//------------------------------------------------------------------------------
vtkOctreeVolumeCompositor::vtkOctreeVolumeCompositor()
{
  this->Batch = vtkProcessModule::GetProcessType() == vtkProcessModule::PROCESS_BATCH;
}

//------------------------------------------------------------------------------
vtkOctreeVolumeCompositor::~vtkOctreeVolumeCompositor()
{
  this->StopObserving();
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeCompositor::StopObserving()
{
  if (vtkRenderer* ren = this->Renderer)
  {
    for (unsigned long& tag : this->Observers)
    {
      ren->RemoveObserver(tag);
      tag = 0;
    }
  }
  this->Renderer = nullptr;
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeCompositor::SetView(vtkPVRenderView* view)
{
  vtkRenderer* ren = view ? view->GetRenderer() : nullptr;
  if (view == this->View && ren == this->Renderer)
  {
    return;
  }
  this->StopObserving();
  this->View = view;
  this->Renderer = ren;
  if (ren)
  {
    this->Observers[0] = ren->AddObserver(
      vtkCommand::StartEvent, this, &vtkOctreeVolumeCompositor::OnStart, AfterSynchronizers);
    this->Observers[1] = ren->AddObserver(vtkCommand::EndEvent, this,
      &vtkOctreeVolumeCompositor::OnEndBeforeSynchronizers, BeforeSynchronizers);
    this->Observers[2] = ren->AddObserver(vtkCommand::EndEvent, this,
      &vtkOctreeVolumeCompositor::OnEndAfterSynchronizers, AfterSynchronizers);
  }
}

//------------------------------------------------------------------------------
vtkIceTCompositePass* vtkOctreeVolumeCompositor::FindIceTPass()
{
  // vtkIceTSynchronizedRenderers installs a camera pass delegating to its IceT pass. (An image
  // processing pass in front of it would capture the framebuffer instead of IceT's tile.)
  vtkCameraPass* camera =
    this->Renderer ? vtkCameraPass::SafeDownCast(this->Renderer->GetPass()) : nullptr;
  return camera ? vtkIceTCompositePass::SafeDownCast(camera->GetDelegatePass()) : nullptr;
}

//------------------------------------------------------------------------------
std::string vtkOctreeVolumeCompositor::LocalFallbackReason()
{
  if (!this->Mapper || !this->Volume || !this->Renderer)
  {
    return "no volume";
  }
  if (!this->Volume->GetVisibility())
  {
    return "the volume is hidden";
  }
  if (this->View && this->View->GetUseOrderedCompositing())
  {
    return "the view uses ordered compositing (another representation needs it)";
  }
  if (this->Renderer->GetSelector())
  {
    return "a hardware selection pass";
  }
  vtkIceTCompositePass* icet = this->FindIceTPass();
  if (!icet)
  {
    return "no IceT compositing pass";
  }
  const int* tiles = icet->GetTileDimensions();
  if (tiles[0] * tiles[1] > 1)
  {
    return "a tile display";
  }
  return std::string();
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeCompositor::OnStart(vtkObject*, unsigned long, void*)
{
  this->FrameExact = false;
  this->Pending.clear();
  if (this->Mapper)
  {
    this->Mapper->SetDeferCasting(false);
    this->Mapper->ClearDeferredFrame();
  }
  this->LastExchangeTime = this->LastCastTime = this->LastWaitTime = 0;
  this->LastBytesSent = this->LastBytesReceived = 0;
  vtkMultiProcessController* global = vtkMultiProcessController::GetGlobalController();
  if (!this->Configured || !global || global->GetNumberOfProcesses() < 2)
  {
    this->LastFrameExact = false;
    this->LastFallbackReason = "not configured: " + this->NotConfiguredReason;
    vtkVLogF(PARAVIEW_LOG_RENDERING_VERBOSITY(), "Octree Volume: left to IceT, %s",
      this->LastFallbackReason.c_str());
    this->WarnIfProjectionBlended();
    return;
  }
  if (!this->Controller)
  {
    // Our own communicator, so that nothing else's messages can meet ours (collective: every
    // rank comes here at its first configured frame).
    this->Controller.TakeReference(global->PartitionController(0, global->GetLocalProcessId()));
    if (!this->Controller)
    {
      this->Controller = global;
    }
  }
  const std::string reason = this->LocalFallbackReason();
  int local = reason.empty() ? 1 : 0, all = 0;
  this->Controller->AllReduce(&local, &all, 1, vtkCommunicator::MIN_OP);
  this->FrameExact = all == 1;
  this->LastFrameExact = this->FrameExact;
  this->LastFallbackReason =
    this->FrameExact ? std::string() : (reason.empty() ? "another rank cannot" : reason);
  if (this->FrameExact)
  {
    // Inside IceT's pass the mapper now only prepares the frame and records its camera.
    this->Mapper->SetDeferCasting(true);
    ++this->NumberOfExactFrames;
  }
  else
  {
    ++this->NumberOfFallbackFrames;
  }
  vtkVLogF(PARAVIEW_LOG_RENDERING_VERBOSITY(), "Octree Volume: %s%s",
    this->FrameExact ? "exact compositing" : "left to IceT, ", this->LastFallbackReason.c_str());
  this->WarnIfProjectionBlended();
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeCompositor::WarnIfProjectionBlended()
{
  vtkMultiProcessController* global = vtkMultiProcessController::GetGlobalController();
  if (this->FrameExact || !this->Mapper || !IsProjection(this->Mapper->GetBlendMode()) || !global ||
    global->GetNumberOfProcesses() < 2 || this->LastFallbackReason == "no volume" ||
    this->LastFallbackReason == "the volume is hidden" ||
    this->LastFallbackReason == "a hardware selection pass" ||
    this->LastFallbackReason == this->WarnedReason)
  {
    return;
  }
  this->WarnedReason = this->LastFallbackReason;
  vtkWarningMacro(<< "maximum and minimum intensity projections are combined across ranks only "
                     "by the exact compositing; this frame is left to IceT ("
                  << this->LastFallbackReason
                  << "), which blends the ranks' projections: the image depends on the number "
                     "of ranks");
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeCompositor::OnEndBeforeSynchronizers(vtkObject*, unsigned long, void*)
{
  if (this->FrameExact)
  {
    this->Exchange();
  }
  if (this->Mapper)
  {
    this->Mapper->SetDeferCasting(false);
  }
  this->FrameExact = false;
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeCompositor::OnEndAfterSynchronizers(vtkObject*, unsigned long, void*)
{
  if (!this->Pending.empty() && this->Mapper && this->Renderer)
  {
    // pvbatch's root: over the pushed composite, after FXAA, as one rank draws its volumes.
    this->Mapper->DrawImage(
      this->Renderer, this->PendingSize[0], this->PendingSize[1], this->Pending.data());
  }
  this->Pending.clear();
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeCompositor::Exchange()
{
  vtkMultiProcessController* c = this->Controller;
  const int rank = c->GetLocalProcessId();
  const int ranks = c->GetNumberOfProcesses();
  double exchange = 0;
  auto timed = [&exchange](auto&& step)
  {
    const double t0 = vtkTimerLog::GetUniversalTime();
    step();
    exchange += vtkTimerLog::GetUniversalTime() - t0;
  };

  // The camera of the frame: the one the mapper saw inside IceT's pass, from the lowest rank
  // that prepared a frame (all such ranks saw the same; ranks whose piece is out of view did not
  // draw). No rank drew: nothing of the volume is in view.
  double camera[18] = {};
  int viewport[2] = { 0, 0 };
  const bool prepared = this->Mapper->GetDeferredFrame(camera, viewport);
  int first = ranks;
  timed(
    [&]
    {
      int candidate = prepared ? rank : ranks;
      c->AllReduce(&candidate, &first, 1, vtkCommunicator::MIN_OP);
      if (first < ranks)
      {
        camera[16] = viewport[0];
        camera[17] = viewport[1];
        c->Broadcast(camera, 18, first);
      }
    });
  if (first == ranks)
  {
    this->LastExchangeTime = exchange;
    return;
  }
  const int physical[2] = { int(camera[16]), int(camera[17]) };

  // IceT's composite of the opaque geometry on the root: its size and depth, for every rank.
  vtkSynchronizedRenderers::vtkRawImage tile;
  int header[3] = { 0, 0, 0 }; // width, height, depth present
  std::vector<float> depth;
  timed(
    [&]
    {
      vtkIceTCompositePass* icet = this->FindIceTPass();
      if (rank == 0 && icet)
      {
        icet->GetLastRenderedTile(tile);
        vtkFloatArray* d = icet->GetLastRenderedDepths();
        if (tile.IsValid() && tile.GetRawPtr()->GetNumberOfComponents() == 4)
        {
          header[0] = tile.GetWidth();
          header[1] = tile.GetHeight();
          header[2] = d && d->GetNumberOfTuples() == vtkIdType(header[0]) * header[1] ? 1 : 0;
          if (header[2])
          {
            depth.assign(d->GetPointer(0), d->GetPointer(0) + d->GetNumberOfTuples());
          }
        }
      }
      c->Broadcast(header, 3, 0);
      if (header[2])
      {
        depth.resize(std::size_t(header[0]) * std::size_t(header[1]));
        c->Broadcast(depth.data(), vtkIdType(depth.size()), 0);
      }
    });
  // Without IceT's tile (it composited nothing here), the viewport IceT rendered into.
  const int tileSize[2] = { header[0] > 0 ? header[0] : physical[0],
    header[1] > 0 ? header[1] : physical[1] };

  // This rank's piece, cast with the rays stopping at the whole scene's opaque depth.
  vtkOctreeVolumeMapper::CastImage image;
  const double castStart = vtkTimerLog::GetUniversalTime();
  const bool cast = prepared &&
    this->Mapper->CastDeferredFrame(camera, physical[0], physical[1], tileSize[0], tileSize[1],
      header[2] ? depth.data() : nullptr, image);
  this->LastCastTime = vtkTimerLog::GetUniversalTime() - castStart;

  // Ranks finish casting at different times: wait for all apart, so that the exchange's time
  // is its own.
  const double waitStart = vtkTimerLog::GetUniversalTime();
  c->Barrier();
  this->LastWaitTime = vtkTimerLog::GetUniversalTime() - waitStart;

  std::vector<float> rgba;
  int castSize[2] = { 0, 0 };
  timed(
    [&]
    {
      // The box of this rank's non-empty pixels, packed as a layer. In the intensity projections
      // a pixel whose extreme is transparent still counts: another piece's visible value may
      // not be the ray's extreme.
      const bool values = cast && !image.value.empty();
      const int floats = values ? IntensityLayerFloats : LayerFloats;
      int box[4] = { 0, 0, -1, -1 }; // x0, y0, x1, y1
      if (cast)
      {
        box[0] = image.width;
        box[1] = image.height;
        for (int y = 0; y < image.height; ++y)
        {
          for (int x = 0; x < image.width; ++x)
          {
            const std::size_t i = std::size_t(y) * image.width + x;
            if (values ? image.value[i] == image.value[i] : image.rgba[4 * i + 3] > 0)
            {
              box[0] = std::min(box[0], x);
              box[1] = std::min(box[1], y);
              box[2] = std::max(box[2], x);
              box[3] = std::max(box[3], y);
            }
          }
        }
      }
      const int w = std::max(0, box[2] - box[0] + 1), h = std::max(0, box[3] - box[1] + 1);
      std::vector<float> packed(std::size_t(w) * h * floats);
      for (int y = 0; y < h; ++y)
      {
        for (int x = 0; x < w; ++x)
        {
          const std::size_t from = std::size_t(y + box[1]) * image.width + (x + box[0]);
          float* to = &packed[(std::size_t(y) * w + x) * floats];
          std::copy(&image.rgba[4 * from], &image.rgba[4 * from] + 4, to);
          to[4] = image.depth[from];
          if (values)
          {
            EncodeValue(image.value[from], to + 5);
          }
        }
      }
      const int mine[HeaderInts] = { box[0], box[1], w, h, cast ? image.width : 0,
        cast ? image.height : 0, floats };
      std::vector<int> headers(rank == 0 ? std::size_t(HeaderInts) * ranks : 0);
      c->Gather(mine, headers.data(), HeaderInts, 0);
      std::vector<vtkIdType> lengths(rank == 0 ? ranks : 0), offsets(rank == 0 ? ranks : 0);
      vtkIdType total = 0;
      for (int r = 0; r < (rank == 0 ? ranks : 0); ++r)
      {
        lengths[r] = vtkIdType(headers[HeaderInts * r + 2]) * headers[HeaderInts * r + 3] *
          headers[HeaderInts * r + 6];
        offsets[r] = total;
        total += lengths[r];
        castSize[0] = std::max(castSize[0], headers[HeaderInts * r + 4]);
        castSize[1] = std::max(castSize[1], headers[HeaderInts * r + 5]);
      }
      std::vector<float> received(static_cast<std::size_t>(total));
      c->GatherV(packed.data(), received.data(), vtkIdType(packed.size()), lengths.data(),
        offsets.data(), 0);
      this->LastBytesSent = double(packed.size() * sizeof(float));
      if (rank != 0)
      {
        return;
      }
      this->LastBytesReceived = double(total * sizeof(float));
      if (castSize[0] < 1 || castSize[1] < 1)
      {
        return; // nothing of the volume in view on any rank
      }
      std::vector<Layer> layers;
      bool projected = false;
      for (int r = 0; r < ranks; ++r)
      {
        const int* hd = &headers[HeaderInts * r];
        if (hd[2] > 0 && hd[3] > 0)
        {
          Layer l;
          l.x0 = hd[0];
          l.y0 = hd[1];
          l.width = hd[2];
          l.height = hd[3];
          l.rank = r;
          l.pixels = received.data() + offsets[r];
          l.floats = hd[6];
          projected = projected || l.floats == IntensityLayerFloats;
          layers.push_back(l);
        }
      }
      if (projected)
      {
        // Intensity projections: the extreme across the pieces, classified as each piece did.
        SelectExtremes(layers, castSize[0], castSize[1],
          this->Mapper->GetBlendMode() == vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND, rgba);
        return;
      }
      const int mode = this->Mapper->GetCompositingMode();
      const double termination = mode == vtkOctreeVolumeMapper::FrontToBack
        ? this->Mapper->GetEarlyTerminationOpacity()
        : 2.0;
      CompositeLayers(layers, castSize[0], castSize[1], termination, rgba);
    });

  if (rank == 0 && !rgba.empty())
  {
    timed(
      [&]
      {
        if (this->Batch)
        {
          this->Pending.swap(rgba);
          this->PendingSize[0] = castSize[0];
          this->PendingSize[1] = castSize[1];
        }
        else if (header[0] > 0)
        {
          // pvserver: into IceT's tile, which the client-server synchronizer sends on.
          if (castSize[0] != header[0] || castSize[1] != header[1])
          {
            std::vector<float> resampled;
            Resample(rgba, castSize[0], castSize[1], header[0], header[1], resampled);
            rgba.swap(resampled);
          }
          BlendOver(rgba.data(), header[0], header[1], tile.GetRawPtr()->GetPointer(0));
        }
      });
  }
  this->LastExchangeTime = exchange;
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeCompositor::CompositeLayers(const std::vector<Layer>& layers, int width,
  int height, double terminationOpacity, std::vector<float>& rgba)
{
  // The kernel's ordered compositing, which the mapper's multiblock path uses too.
  std::vector<ov::ImageLayer> views;
  views.reserve(layers.size());
  for (const Layer& l : layers)
  {
    views.push_back(KernelView(l));
  }
  ov::CompositeLayers(views, width, height, terminationOpacity, false, 0, rgba, nullptr);
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeCompositor::EncodeValue(double v, float parts[2])
{
  parts[0] = static_cast<float>(v);
  parts[1] = v == v && std::isfinite(parts[0]) ? static_cast<float>(v - double(parts[0])) : 0.f;
}

//------------------------------------------------------------------------------
double vtkOctreeVolumeCompositor::DecodeValue(const float parts[2])
{
  return double(parts[0]) + double(parts[1]);
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeCompositor::SelectExtremes(
  const std::vector<Layer>& layers, int width, int height, bool maximum, std::vector<float>& rgba)
{
  // The values decoded to doubles, one array per layer.
  std::vector<std::vector<double>> values;
  std::vector<ov::ImageLayer> views;
  for (const Layer& l : layers)
  {
    if (l.floats != IntensityLayerFloats || l.width < 1 || l.height < 1)
    {
      continue;
    }
    const std::size_t n = std::size_t(l.width) * std::size_t(l.height);
    values.emplace_back(n);
    for (std::size_t i = 0; i < n; ++i)
    {
      values.back()[i] = DecodeValue(l.pixels + i * IntensityLayerFloats + 5);
    }
    views.push_back(KernelView(l));
  }
  for (std::size_t k = 0; k < views.size(); ++k)
  {
    views[k].value = values[k].data();
  }
  ov::SelectExtremeLayers(views, width, height, maximum, 0, rgba, nullptr, nullptr);
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeCompositor::BlendOver(
  const float* rgba, int width, int height, unsigned char* tile)
{
  const std::size_t n = std::size_t(width) * std::size_t(height);
  for (std::size_t i = 0; i < n; ++i)
  {
    const float* v = rgba + 4 * i;
    if (!(v[3] > 0))
    {
      continue;
    }
    unsigned char* c = tile + 4 * i;
    const double keep = 1.0 - std::min(1.0, double(v[3]));
    for (int k = 0; k < 4; ++k)
    {
      const double value = 255.0 * double(v[k]) + keep * c[k];
      c[k] = static_cast<unsigned char>(std::lround(std::min(255.0, std::max(0.0, value))));
    }
  }
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeCompositor::Resample(const std::vector<float>& in, int inWidth, int inHeight,
  int outWidth, int outHeight, std::vector<float>& out)
{
  out.assign(std::size_t(outWidth) * std::size_t(outHeight) * 4, 0.f);
  auto coordinate = [](int o, int outSize, int inSize, int& i0, int& i1, double& w)
  {
    // Texel centres: output pixel centre (o + 1/2) / outSize in texture coordinates.
    const double u = (o + 0.5) * inSize / outSize - 0.5;
    const double f = std::floor(u);
    w = u - f;
    i0 = std::min(std::max(int(f), 0), inSize - 1);
    i1 = std::min(std::max(int(f) + 1, 0), inSize - 1);
  };
  for (int y = 0; y < outHeight; ++y)
  {
    int y0, y1;
    double wy;
    coordinate(y, outHeight, inHeight, y0, y1, wy);
    for (int x = 0; x < outWidth; ++x)
    {
      int x0, x1;
      double wx;
      coordinate(x, outWidth, inWidth, x0, x1, wx);
      auto at = [&](int xx, int yy, int k)
      { return double(in[4 * (std::size_t(yy) * inWidth + xx) + k]); };
      for (int k = 0; k < 4; ++k)
      {
        const double bottom = at(x0, y0, k) + wx * (at(x1, y0, k) - at(x0, y0, k));
        const double top = at(x0, y1, k) + wx * (at(x1, y1, k) - at(x0, y1, k));
        out[4 * (std::size_t(y) * outWidth + x) + k] = float(bottom + wy * (top - bottom));
      }
    }
  }
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeCompositor::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Configured: " << this->Configured << "\n";
  os << indent << "LastFrameExact: " << this->LastFrameExact << "\n";
  os << indent << "LastFallbackReason: " << this->LastFallbackReason << "\n";
  os << indent << "LastExchangeTime: " << this->LastExchangeTime << "\n";
  os << indent << "LastCastTime: " << this->LastCastTime << "\n";
  os << indent << "LastWaitTime: " << this->LastWaitTime << "\n";
  os << indent << "LastBytesSent: " << this->LastBytesSent << "\n";
  os << indent << "LastBytesReceived: " << this->LastBytesReceived << "\n";
  os << indent << "NumberOfExactFrames: " << this->NumberOfExactFrames << "\n";
  os << indent << "NumberOfFallbackFrames: " << this->NumberOfFallbackFrames << "\n";
}
