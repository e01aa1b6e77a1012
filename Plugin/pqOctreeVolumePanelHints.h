// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   pqOctreeVolumePanelHints
 * @brief   GUI behaviour: the Properties panel shows for "Octree Volume" what it draws, no more.
 *
 * The volume properties of an image's representation are exposed by ParaView's own XML
 * (views_and_representations.xml, UniformGridRepresentation, group "Volume Rendering") with a
 * group decorator that shows them only while the Representation is "Volume" or "NVIDIA IndeX".
 * A plugin's XML can add a representation type but cannot change those hints, so without this
 * behaviour the panel hides every volume property for "Octree Volume", those it draws (Scalar
 * Opacity Unit Distance, Shade, the separate opacity array, Multi Components Mapping, cropping)
 * included.
 *
 * When a representation proxy that offers "Octree Volume" appears on the client, this
 * auto-start object edits the hints of that proxy instance (copies; the proxy definitions are not
 * touched) before the panel reads them:
 *   - every property group shown for Representation "Volume" is shown for "Octree Volume" too;
 *   - the properties that "Octree Volume" does not draw (listed in IgnoredProperties in the
 *     .cxx: the 2-D transfer function, the smart mapper's render mode, the GPU mapper's global
 *     illumination and scattering, blend modes, isosurfaces and slices) get a decorator that
 *     hides them while the Representation is "Octree Volume".
 * ParaView's pqProxyWidget then does the rest, and updates the panel whenever the Representation
 * changes. Python and state files are unaffected (hints are GUI metadata).
 */
#ifndef pqOctreeVolumePanelHints_h
#define pqOctreeVolumePanelHints_h

#include <QObject>

class pqRepresentation;
class vtkSMProxy;

class pqOctreeVolumePanelHints : public QObject
{
  Q_OBJECT
  typedef QObject Superclass;

public:
  pqOctreeVolumePanelHints(QObject* p = nullptr);
  ~pqOctreeVolumePanelHints() override;

  void startup();
  void shutdown();

  /**
   * Edits the hints of one representation proxy as described above; does nothing for proxies
   * without the "Octree Volume" property group of our XML, and nothing the second time.
   */
  static void UpdateHints(vtkSMProxy* proxy);

private Q_SLOTS:
  void onRepresentationAdded(pqRepresentation* rep);

private:
  Q_DISABLE_COPY(pqOctreeVolumePanelHints)
};

#endif
