"""Perspective pictures of a run's map beside the true scene, drawn by `rgbdlab render` (Mesa's
headless OpenGL), for the report's map error section."""

import os
import subprocess


def perspective_picture(rep, row, map_ply, rgbdlab, clip_cm, run_file):
    """Adds RUN's map (map_ply, coloured by error as the top views are) beside the dataset's
    scene.ply, seen in perspective, to `rep`; a line saying why where it cannot be drawn."""
    scene = run_file(row, "dataset/scene.ply")
    if not rgbdlab or not scene:
        return
    name = "map_perspective_" + "".join(ch if ch.isalnum() or ch in "._-" else "_"
                                        for ch in row["run_id"]) + ".png"
    out = os.path.join(rep.out_dir, name)
    done = subprocess.run([rgbdlab, "render", map_ply, scene, "-o", out, "--clip-cm",
                           "%g" % clip_cm, "--width", "640", "--height", "440"],
                          capture_output=True, text=True)
    if done.returncode != 0:
        lines = (done.stderr or done.stdout).strip().splitlines()
        rep.add("(no perspective picture of %s: %s)" % (row["run_id"],
                                                        lines[-1] if lines else "render failed"))
        rep.add()
        return
    rep.add("![map beside the true scene, perspective: %s](%s)" % (row["run_id"], name))
    rep.add()
