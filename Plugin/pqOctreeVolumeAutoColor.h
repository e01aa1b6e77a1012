// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   pqOctreeVolumeAutoColor
 * @brief   GUI behaviour: switching a dataset to "Octree Volume" colours it as "Volume" would.
 *
 * ParaView picks a colour array and sets up its transfer functions when a dataset is switched to
 * the type named "Volume" (vtkSMPVRepresentationProxy::SetRepresentationType), but for no other
 * name. This auto-start object does the same for "Octree Volume": when a representation's type
 * becomes "Octree Volume" and it colours by no array, it picks the first point array of the
 * ColorArrayName domain (else the first array), colours by it and rescales the transfer function
 * to the data range, so the colour-map editor edits what is drawn.
 */
#ifndef pqOctreeVolumeAutoColor_h
#define pqOctreeVolumeAutoColor_h

#include <QObject>

class pqRepresentation;

class pqOctreeVolumeAutoColor : public QObject
{
  Q_OBJECT
  typedef QObject Superclass;

public:
  pqOctreeVolumeAutoColor(QObject* p = nullptr);
  ~pqOctreeVolumeAutoColor() override;

  void startup();
  void shutdown();

private Q_SLOTS:
  void onRepresentationAdded(pqRepresentation* rep);

private:
  Q_DISABLE_COPY(pqOctreeVolumeAutoColor)
};

#endif
