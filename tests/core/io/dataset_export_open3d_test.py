#!/usr/bin/env python3
"""Open3D reads `rgbdlab export --to orbslam2` as a TUM sequence and gets the dataset's points.

Usage: dataset_export_open3d_test.py RGBDLAB_BINARY SCENARIO.yaml. Simulates the scenario at a
Unix start time, exports it, and for every pair of associations.txt builds Open3D's point cloud
with RGBDImage.create_from_tum_format (5000 per metre, depth cut at 4 m) and the intrinsics of
orbslam2.yaml. The reference is the pinhole back-projection of the dataset's own depth PNG with
the intrinsics of its calibration.yaml (x = (u - cx) z / fx), and the colours of its RGB PNG.
Exits 77 (skipped) when Open3D is not installed.
"""
import subprocess
import sys
import tempfile
from pathlib import Path

try:
    import numpy as np
    import open3d as o3d
    import yaml
except ImportError as e:  # python3-open3d is not installed
    print(f"skipped: {e}")
    sys.exit(77)


def opencv_yaml(path):
    """A FileStorage YAML file as PyYAML reads it: without OpenCV's '%YAML:1.0' line."""
    lines = Path(path).read_text().splitlines()
    return yaml.safe_load("\n".join(l for l in lines if not l.startswith("%YAML")))


def main():
    binary, scenario = sys.argv[1], sys.argv[2]
    with tempfile.TemporaryDirectory() as tmp:
        dataset, out = Path(tmp) / "dataset", Path(tmp) / "orbslam2"
        subprocess.run([binary, "simulate", scenario, "-o", str(dataset),
                        "--set", "dataset.start_time=1311868164.363181", "--preview-frames", "0"],
                       check=True, stdout=subprocess.DEVNULL)
        subprocess.run([binary, "export", str(dataset), "--to", "orbslam2", "-o", str(out)],
                       check=True, stdout=subprocess.DEVNULL)
        calibration = opencv_yaml(dataset / "calibration.yaml")
        k = calibration["rgb_intrinsics"] if calibration["depth_registered"] else \
            calibration["ir_intrinsics"]
        settings = opencv_yaml(out / "orbslam2.yaml")
        intrinsic = o3d.camera.PinholeCameraIntrinsic(
            settings["Camera.width"], settings["Camera.height"], settings["Camera.fx"],
            settings["Camera.fy"], settings["Camera.cx"], settings["Camera.cy"])
        pairs = [l.split() for l in (out / "associations.txt").read_text().splitlines()]
        assert pairs, "associations.txt is empty"
        for t_rgb, rgb, t_depth, depth in pairs:
            assert abs(float(t_rgb) - float(t_depth)) < 0.02, (t_rgb, t_depth)
            assert float(t_depth) > 1311868164.0, t_depth  # the Unix start time
            rgbd = o3d.geometry.RGBDImage.create_from_tum_format(
                o3d.io.read_image(str(out / rgb)), o3d.io.read_image(str(out / depth)),
                convert_rgb_to_intensity=False)
            cloud = o3d.geometry.PointCloud.create_from_rgbd_image(rgbd, intrinsic)
            points = np.asarray(cloud.points)

            # the dataset's own points
            raw = np.asarray(o3d.io.read_image(str(dataset / depth))).astype(np.float64)
            colour = np.asarray(o3d.io.read_image(str(dataset / rgb)))
            z = raw / calibration["depth_scale"]
            v, u = np.nonzero((z > 0) & (z <= 4.0))
            z = z[v, u]
            expected = np.stack([(u - k["cx"]) * z / k["fx"], (v - k["cy"]) * z / k["fy"], z], 1)
            assert len(points) == len(expected) > 1000, (depth, len(points), len(expected))
            error = np.abs(points - expected).max()
            assert error < 1e-5, f"{depth}: points differ by {error} m"
            colour_error = np.abs(np.asarray(cloud.colors) * 255.0 - colour[v, u]).max()
            assert colour_error < 0.51, f"{rgb}: colours differ by {colour_error}"
        print(f"ok: {len(pairs)} pairs, {len(points)} points in the last")


if __name__ == "__main__":
    main()
