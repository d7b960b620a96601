#pragma once
// Engine snapshot to VTK data: spheres as points with radius and the colour field, walls as
// polygons, the membrane as triangles, the fitted shear band as a disc, force chains as lines.
// Needs no display (tested headless).
#include <vtkSmartPointer.h>

#include "triaxlab/local_strain.h"
#include "triaxlab/render/scene_options.h"
#include "triaxlab/shear_band.h"
#include "triaxlab/triaxial_protocol.h"

class vtkPolyData;

namespace triaxlab::render {

/// Per-sphere values of a colour field, in the unit of colorFieldTitle(). shear_strain, d2min
/// and rotation are measured from `reference` when referenceApplies(), else from the start of
/// shearing (rotation: as accumulated).
std::vector<double> colorValues(const Snapshot& snapshot, ColorField field, const Snapshot* reference = nullptr);
/// What the colour bar shows for these values of a field.
struct ColorScale {
    double min = 0, max = 1;     ///< the colour range [unit of colorFieldTitle()]
    std::string title;           ///< colorFieldTitle(), with what a flat field means
    std::vector<double> ticks;   ///< labelled values: round steps of 1, 2 or 5 x 10^k inside [min, max]
    std::string labelFormat;     ///< printf format of the labels ("%.1f")
};
/// The colour bar of `values` of `field`: their range with round labels. A field that is zero
/// everywhere (displacement, rotation, local strain or D2min before shearing starts, or at the
/// strain reference itself: `fromReference`) shows 0 .. 1 and says so in the title; one value
/// everywhere gets a margin around it. Never a range of rounding noise such as 0 .. 1e-13.
ColorScale colorScale(ColorField field, const std::vector<double>& values, bool fromReference = false);

/// Whether `reference` (may be null) can be the strain reference of `snapshot`: the same spheres.
bool referenceApplies(const Snapshot& snapshot, const Snapshot* reference);
/// Local strain of each sphere since the reference (as colorValues), neighbours within three
/// mean radii; all zero before shearing with no reference.
LocalStrain localStrainOf(const Snapshot& snapshot, const Snapshot* reference);

/// The band to draw: the engine's (snapshot.latest.band) when it has spheres and no reference
/// of the options applies (the engine measures from the start of shearing); otherwise detected
/// from the local shear strain since the options' reference.
/// `shearStrain` [-] per sphere, when the caller has it already (it is the local shear strain
/// since the options' reference), saves computing it again.
ShearBand shownBand(const Snapshot& snapshot, const SceneOptions& options, const std::vector<double>* shearStrain = nullptr);
/// The band's plane clipped to the specimen (the cylinder of the walls or the membrane,
/// between the platens) and, with a half cut, to the back half: one convex polygon with cell
/// array "normal" = band.normal. Empty when the band is not localised.
vtkSmartPointer<vtkPolyData> bandPlanePolyData(const ShearBand& band, const WallSystem& walls, const SceneOptions& options = {});

/// Points (shown spheres), point arrays "radius" [m] and "color" (the field), verts.
vtkSmartPointer<vtkPolyData> spherePolyData(const Snapshot& snapshot, const SceneOptions& options);
/// The same with the colour values of every sphere given (colorValues(snapshot, options.color, ...)).
vtkSmartPointer<vtkPolyData> spherePolyData(const Snapshot& snapshot, const SceneOptions& options, const std::vector<double>& values);
/// Platens (cells with wall_id -1, -2) and segment bands (wall_id = segment), drawn radius
/// exaggerated per the options. With an active membrane, the platens only.
vtkSmartPointer<vtkPolyData> wallPolyData(const Snapshot& snapshot, const SceneOptions& options);
/// The membrane's triangles at its node centres (empty when it is not active), radial bulge
/// exaggerated per the options; with a half cut, triangles whose centroid lies in front of the
/// cut plane are left out.
vtkSmartPointer<vtkPolyData> membranePolyData(const Snapshot& snapshot, const SceneOptions& options);
/// Lines between touching centres with point array "force" [N]; chains weaker than the mean
/// contact force are left out.
vtkSmartPointer<vtkPolyData> forceChainPolyData(const Snapshot& snapshot, const SceneOptions& options);

}  // namespace triaxlab::render
