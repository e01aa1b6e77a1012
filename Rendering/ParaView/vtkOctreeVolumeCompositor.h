// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkOctreeVolumeCompositor
 * @brief   Composites the pieces of an Octree Volume across MPI ranks in floating point.
 *
 * ParaView 5.11 blends the ranks' images of a translucent volume with IceT on 8-bit colours,
 * truncating at every blend, and applies FXAA to the composited image (volumes included) where
 * one rank applies it before the volumes: the picture then depends on the number of ranks. With
 * this compositor the volume takes no part in IceT's compositing; instead, per frame:
 *
 * 1. StartEvent of the view's renderer (an observer below the synchronizers' priority, so the
 *    camera and image reduction factor are already broadcast): every rank decides whether the
 *    frame can be composited exactly (one all-reduce, so that all ranks decide alike). If so the
 *    mapper defers its work: inside IceT's pass it prepares the frame and records the camera it
 *    was called with, but neither casts nor draws, so IceT composites the opaque geometry only
 *    (by depth: the representation asks for depth compositing in this mode).
 * 2. EndEvent, before the synchronizers: the root rank holds IceT's composited colour and depth of
 *    the whole scene's opaque geometry. It broadcasts the depth; every rank casts its piece with
 *    the rays stopping at that depth, into a premultiplied float image on the whole dataset's
 *    sample grid, and sends the part that is not empty to the root (one gather over a duplicate
 *    of the global communicator). The root composites the partial images per pixel in visibility
 *    order (by the depth of each piece's first contribution: pieces are convex and disjoint, so
 *    that is their order along the ray).
 *    Maximum and minimum intensity projections combine by the extreme instead: each rank sends
 *    with every pixel the extreme scalar its piece's stretch of the ray met, and the root takes
 *    per pixel the piece with the largest (smallest) one, whose colour is the classification of
 *    that extreme (every rank classifies with the same tables): the one-rank image, whatever the
 *    number of ranks.
 * 3. The root puts the result into the final image with one rounding: pvbatch draws it after the
 *    synchronizer has pushed the composited geometry and applied FXAA (EndEvent, after the
 *    synchronizers), as one rank draws volumes after FXAA; pvserver blends it into IceT's
 *    composited tile before the client-server synchronizer sends that to the client.
 *
 * Frames that cannot be composited this way fall back to the mapper drawing inside IceT's pass,
 * on every rank alike: a view that uses ordered compositing (another representation needs it),
 * no IceT pass or more than one tile, a hardware-selection render, an invisible volume. Level-of-
 * detail frames draw the outline instead and need nothing. Nothing here can wait on a rank that
 * does not come: both collectives run at renderer events every rank goes through, and every
 * decision after the first all-reduce derives from values all ranks received. Such fallback
 * frames of an intensity projection on several ranks blend the ranks' projections, which
 * depends on the number of ranks: a warning says so, once per reason.
 */

#ifndef vtkOctreeVolumeCompositor_h
#define vtkOctreeVolumeCompositor_h

#include "OctreeVolumeRenderingParaViewModule.h" // for export macro
#include "vtkObject.h"
#include "vtkSmartPointer.h" // for vtkSmartPointer
#include "vtkWeakPointer.h"  // for vtkWeakPointer

#include <string> // for std::string
#include <vector> // for std::vector

class vtkIceTCompositePass;
class vtkMultiProcessController;
class vtkOctreeVolumeMapper;
class vtkPVRenderView;
class vtkRenderer;
class vtkVolume;

class OCTREEVOLUMERENDERINGPARAVIEW_EXPORT vtkOctreeVolumeCompositor : public vtkObject
{
public:
  static vtkOctreeVolumeCompositor* New();
  vtkTypeMacro(vtkOctreeVolumeCompositor, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The mapper whose pieces are composited and the volume that carries it (not reference
  /// counted: the representation owns all three).
  void SetMapper(vtkOctreeVolumeMapper* mapper) { this->Mapper = mapper; }
  void SetVolume(vtkVolume* volume) { this->Volume = volume; }

  /// Watches the frames of this view's renderer (nullptr: none).
  void SetView(vtkPVRenderView* view);

  ///@{
  /**
   * Whether the representation configured the view for this compositor (depth compositing of
   * the rest of the scene, more than one rank, one tile). Must be the same on every rank; it is
   * decided in the view's update pass. Default off.
   */
  vtkSetMacro(Configured, bool);
  vtkGetMacro(Configured, bool);
  ///@}

  /// Why the representation did not configure the view for the compositor (for the frames'
  /// fallback reason and ParaView's rendering log).
  void SetNotConfiguredReason(const std::string& why) { this->NotConfiguredReason = why; }

  ///@{
  /**
   * What the last frame did: whether it was composited exactly (else why not), the seconds spent
   * in communication and blending on this rank (broadcast, gather, per-pixel compositing; the
   * casting and the wait for slower ranks not included), the seconds spent casting, the seconds
   * waited for the other ranks to finish casting, and the bytes this rank sent and received.
   */
  vtkGetMacro(LastFrameExact, bool);
  const char* GetLastFallbackReason() { return this->LastFallbackReason.c_str(); }
  vtkGetMacro(LastExchangeTime, double);
  vtkGetMacro(LastCastTime, double);
  vtkGetMacro(LastWaitTime, double);
  vtkGetMacro(LastBytesSent, double);
  vtkGetMacro(LastBytesReceived, double);
  vtkGetMacro(NumberOfExactFrames, int);
  vtkGetMacro(NumberOfFallbackFrames, int);
  ///@}

  /// A piece's partial image: `width` x `height` pixels at (x0, y0) of the whole image, rows
  /// from the bottom, `floats` floats per pixel: premultiplied red, green, blue, alpha, and the
  /// window depth of the piece's first contribution (5); in the intensity projections (7) then
  /// the extreme scalar as a high and a low part (EncodeValue). `rank` breaks ties.
  struct Layer
  {
    int x0 = 0, y0 = 0, width = 0, height = 0, rank = 0;
    const float* pixels = nullptr;
    int floats = 5;
  };

  ///@{
  /// A double as two floats, high = float(v) and low = float(v - high) (about 48 bits; NaN
  /// stays NaN), and back.
  static void EncodeValue(double v, float parts[2]);
  static double DecodeValue(const float parts[2]);
  ///@}

  /**
   * Composites the layers per pixel, front to back in the order of their depths, into `rgba`
   * (premultiplied, 4 floats per pixel of a `width` x `height` image, zero where no layer has
   * anything). Once the accumulated opacity reaches `terminationOpacity` the layers behind are
   * left out, as the single ray stops (1 or more: never).
   */
  static void CompositeLayers(const std::vector<Layer>& layers, int width, int height,
    double terminationOpacity, std::vector<float>& rgba);

  /**
   * Combines the maximum (`maximum` true) or minimum intensity projections of the layers (of 7
   * floats per pixel; others are ignored) into `rgba` (4 floats per pixel, zero where no layer
   * has a value): per pixel the RGBA of the layer with the largest (smallest) extreme scalar,
   * ties to the nearer depth, then the lower rank (ov::SelectExtremeLayers).
   */
  static void SelectExtremes(const std::vector<Layer>& layers, int width, int height, bool maximum,
    std::vector<float>& rgba);

  /**
   * Blends a premultiplied float image over a premultiplied 8-bit RGBA image of the same size
   * (IceT's composite on a transparent black background), rounding once: c = v + (1 - a_v) c.
   */
  static void BlendOver(const float* rgba, int width, int height, unsigned char* tile);

  /**
   * Resamples a premultiplied float image to another size as linear texture filtering does
   * (texel centres, clamped at the edges).
   */
  static void Resample(const std::vector<float>& in, int inWidth, int inHeight, int outWidth,
    int outHeight, std::vector<float>& out);

protected:
  vtkOctreeVolumeCompositor();
  ~vtkOctreeVolumeCompositor() override;

  void OnStart(vtkObject*, unsigned long, void*);
  void OnEndBeforeSynchronizers(vtkObject*, unsigned long, void*);
  void OnEndAfterSynchronizers(vtkObject*, unsigned long, void*);
  /// This rank's reason not to composite exactly, or "" when it can.
  std::string LocalFallbackReason();
  vtkIceTCompositePass* FindIceTPass();
  void Exchange();
  void StopObserving();
  /// Warns once per reason when a frame of an intensity projection on several ranks is left to
  /// IceT's blend.
  void WarnIfProjectionBlended();

  vtkOctreeVolumeMapper* Mapper = nullptr;
  vtkVolume* Volume = nullptr;
  vtkWeakPointer<vtkPVRenderView> View;
  vtkWeakPointer<vtkRenderer> Renderer;
  unsigned long Observers[3] = { 0, 0, 0 };
  vtkSmartPointer<vtkMultiProcessController> Controller; // a duplicate of the global one
  bool Configured = false;
  std::string NotConfiguredReason = "not updated yet";
  bool FrameExact = false;    // the current frame is composited here
  bool Batch = false;         // pvbatch: the root draws after the synchronizers
  std::vector<float> Pending; // the root's composite, drawn after the synchronizers
  int PendingSize[2] = { 0, 0 };

  bool LastFrameExact = false;
  std::string LastFallbackReason;
  std::string WarnedReason;
  double LastExchangeTime = 0;
  double LastCastTime = 0;
  double LastWaitTime = 0;
  double LastBytesSent = 0;
  double LastBytesReceived = 0;
  int NumberOfExactFrames = 0;
  int NumberOfFallbackFrames = 0;

private:
  vtkOctreeVolumeCompositor(const vtkOctreeVolumeCompositor&) = delete;
  void operator=(const vtkOctreeVolumeCompositor&) = delete;
};

#endif
