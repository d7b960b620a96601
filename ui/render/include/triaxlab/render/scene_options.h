#pragma once
// What the 3D view shows: shared by the GUI and the headless snapshot. No VTK types.
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace triaxlab { struct Snapshot; }

namespace triaxlab::render {

enum class ColorField { Radius, Displacement, Rotation, Velocity, ContactForce, ShearStrain, D2min };
enum class CameraView { Front, Top, Iso };

/// Name used on the command line and in menus ("radius", "displacement", ...).
std::string_view colorFieldName(ColorField field);
/// Colour-bar title with unit ("displacement [mm]").
std::string colorFieldTitle(ColorField field);
std::optional<ColorField> colorFieldFromName(std::string_view name);
const std::vector<ColorField>& allColorFields();
std::optional<CameraView> cameraViewFromName(std::string_view name);

struct SceneOptions {
    ColorField color = ColorField::Radius;
    bool halfCut = false;             ///< remove spheres in front of a vertical plane through the axis
    double cutAngle_deg = 0;          ///< orientation of that plane about z [deg]
    bool showWalls = true;
    double bulgeExaggeration = 1.0;   ///< segment radius drawn as mean + factor (R - mean) [-]
    bool showForceChains = false;     ///< lines between touching centres, width ~ force
    /// State that shear_strain, d2min and rotation are measured from. Null: the start of
    /// shearing (position - displacement; rotation as accumulated). Ignored when it holds a
    /// different number of spheres from the snapshot shown (another specimen).
    std::shared_ptr<const Snapshot> reference;
    /// The fitted shear band plane as a translucent disc, when the band is localised.
    bool showBandPlane = false;
};

}  // namespace triaxlab::render
