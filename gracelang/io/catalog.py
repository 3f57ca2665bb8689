"""The grasp formats by name (plain data, no numpy), in the order that decides shared extensions:
the first format that writes an extension is its default, the content tests run most specific
first and the plain matrix last."""

from __future__ import annotations

from gracelang.io.format import Format

_ALL = (
    Format(
        "matrix",
        "4×4 grasp transforms in gracelang's frame (+z approach, +x closing): .npy (N,4,4), "
        ".npz / JSON with 'transforms' and optional 'scores', 'widths'",
        (".npy", ".npz", ".json"),
        "matrix",
        matcher="matches",
    ),
    Format(
        "gracelang",
        "gracelang's run grasps.npz (transforms, utility, level_satisfied, p_<criterion>)",
        (".npz",),
        "gracelang_npz",
        matcher="matches",
    ),
    Format(
        "contact-graspnet",
        "Contact-GraspNet predictions .npz (pred_grasps_cam, scores, contact_pts per segment); "
        "OpenCV camera frame, needs the camera pose; a pickle, read only with --trusted",
        (".npz",),
        "contact_graspnet",
        matcher="matches",
        camera_frame=True,
        pickled=True,
    ),
    Format(
        "graspnet",
        "graspnetAPI GraspGroup .npy (N,17): score, width, height, depth, R, t, object id; "
        "approach +x, converted by the fingertips",
        (".npy",),
        "graspnet",
        matcher="matches",
    ),
    Format(
        "acronym",
        "ACRONYM HDF5 (grasps/transforms, grasps/qualities/flex/object_in_gripper, "
        "object/file, object/scale); gracelang's frame, in the scaled object's frame",
        (".h5", ".hdf5"),
        "acronym",
        reader="read_h5",
        writer="write_h5",
    ),
    Format(
        "acronym-json",
        "ACRONYM JSON (transforms, quality_flex_object_in_gripper, object, object_scale)",
        (".json",),
        "acronym",
        reader="read_json",
        writer="write_json",
        matcher="matches_json",
    ),
    Format(
        "graspgen-json",
        "GraspGen training JSON (object.file, object.scale, grasps.transforms, "
        "grasps.object_in_gripper)",
        (".json",),
        "acronym",
        reader="read_graspgen_json",
        writer="write_graspgen_json",
        matcher="matches_graspgen_json",
    ),
    Format(
        "graspgen",
        "GraspGen / Isaac Sim isaac_grasp YAML (grasps: name: confidence, position, "
        "orientation {w, xyz}); gracelang's frame, ordered by the names' numbers",
        (".yaml", ".yml"),
        "isaac_grasp",
    ),
    Format(
        "csv",
        "CSV with a header x,y,z,qw,qx,qy,qz[,score,width] (position [m], scalar-first "
        "quaternion; the header decides the order) in gracelang's frame",
        (".csv",),
        "csv_poses",
    ),
)
FORMATS: dict[str, Format] = {f.name: f for f in _ALL}
WRITABLE = tuple(f.name for f in _ALL if f.writer is not None)
