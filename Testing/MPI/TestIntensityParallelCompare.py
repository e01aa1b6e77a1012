"""Compares the images TestIntensityParallel.py rendered on 1 and on N ranks (projections,
2-D transfer functions, shortened steps): every pixel within
1/255 of the one-rank image (measured: identical), something visible, the frames on several ranks
composited across ranks (not left to IceT's blend), no OpenGL error and no warning that the
projections are drawn per rank; shortened steps taken on every rank count (rank 0's samples
over the fixed steps', the image far from the fixed-step one); and the one frame left to IceT on
purpose (ExactParallelCompositing off) warned about and far from the one-rank image.

Usage: pvpython TestIntensityParallelCompare.py <out dir> <rank count>...
"""
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))
import ovtest  # noqa: E402
from ovtest import check, finish  # noqa: E402

out, counts = sys.argv[1], [int(n) for n in sys.argv[2:]]
scenes = ("max", "min", "max_sphere", "max_cells", "min_groups", "tf2d_gradient", "tf2d_array",
          "steps", "steps_fixed", "steps_shaded", "steps_shaded_fixed", "steps_dense",
          "steps_dense_fixed")
# Shortened steps: the fixed-step image differs from the shortened one by at least this RMSE
# (measured 13.6 unlit, 10.7 shaded on one rank, same camera), so that a rank keeping fixed
# steps would be seen.
MIN_FIXED_RMSE = 3.0
# Lengthened steps on the dense field: rank 0 takes at most this share of its fixed steps' samples
# (measured 0.59-0.60x on 1, 2 and 4 ranks; 1.00x before pieces took lengthened steps), and the
# image stays within this RMSE of the fixed-step one (measured 0.124; 1, 2, 4 ranks identical).
MAX_DENSE_SHARE = 0.7
MAX_DENSE_RMSE = 1.0
for n in counts:
    with open(os.path.join(out, "np%d_frames.json" % n)) as f:
        frames = json.load(f)
    check(not frames["gl_errors"], "%d ranks: OpenGL errors %s" % (n, frames["gl_errors"]))
    per_rank = [w for w in frames["warnings"] if "drawn per rank" in w]
    check(not per_rank, "%d ranks: %s" % (n, per_rank))
    # The frame left to IceT: warned about on several ranks, and far from the one-rank image
    # (the comparison below can fail).
    blended = [w for w in frames["warnings"] if "left to IceT" in w]
    check(bool(blended) == (n > 1), "%d ranks: warnings about blended projections: %s"
          % (n, blended))
    if n > 1:
        ref = ovtest.read_png(os.path.join(out, "np1_max_blended.png"))
        img = ovtest.read_png(os.path.join(out, "np%d_max_blended.png" % n))
        e = ovtest.rmse(img, ref)
        print("max_blended (left to IceT), %d ranks vs 1: RMSE %.3f, max %d/255"
              % (n, e, int(np.abs(img - ref).max())))
        check(e > 2, "max_blended, %d ranks: IceT's blend equals the one-rank image (RMSE %.3f)"
              % (n, e))
    for scene in scenes:
        ref = ovtest.read_png(os.path.join(out, "np1_%s.png" % scene))
        check(ovtest.visible(ref) > 0.1, "%s: nothing visible on one rank" % scene)
        img = ovtest.read_png(os.path.join(out, "np%d_%s.png" % (n, scene)))
        e, d = ovtest.rmse(img, ref), int(np.abs(img - ref).max())
        frame = frames[scene]
        print("%s, %d ranks vs 1: RMSE %.3f, max %d/255, %d pixels differ; exact %s %s; root "
              "received %.0f KiB, exchange %.1f ms"
              % (scene, n, e, d, int((np.abs(img - ref).max(axis=-1) > 0).sum()),
                 frame["exact"], frame["reason"], frame.get("received_kib", 0),
                 frame.get("exchange_ms", 0)))
        check(d <= 1, "%s: %d ranks differ from one (max %d/255, RMSE %.2f)" % (scene, n, d, e))
        if n > 1:
            check(frame["exact"], "%s, %d ranks: not combined across ranks (%s)"
                  % (scene, n, frame["reason"]))
        if scene.startswith("tf2d"):
            # The table's x axis spans RTData's whole range on every rank count (not a piece's,
            # nor the other colour array's chosen before).
            lo, hi = frame["x_range"]
            check(lo < 40 and hi > 270, "%s, %d ranks: the 2-D function's x axis spans [%g, %g]"
                  % (scene, n, lo, hi))
        if scene.startswith("steps"):
            # Rank 0 took the joined figures exactly when AdaptiveSteps is on, and more samples
            # than with fixed steps.
            shortened = not scene.endswith("fixed")
            check(frame["piece_steps"] == shortened, "%s, %d ranks: rank 0 took piece steps %s"
                  % (scene, n, frame["piece_steps"]))
            if scene == "steps_dense":
                # Lengthened: fewer samples than fixed steps, the image close to theirs.
                fixed = frames[scene + "_fixed"]
                share = frame["samples"] / max(fixed["samples"], 1)
                other = ovtest.read_png(os.path.join(out, "np1_%s_fixed.png" % scene))
                e_fixed = ovtest.rmse(img, other)
                print("%s, %d ranks: rank 0 samples %d lengthened, %d fixed (%.2fx); RMSE vs "
                      "fixed steps on 1: %.3f" % (scene, n, frame["samples"], fixed["samples"],
                                                  share, e_fixed))
                check(share <= MAX_DENSE_SHARE, "%s, %d ranks: rank 0 took %.2fx the fixed "
                      "steps' samples" % (scene, n, share))
                check(e_fixed <= MAX_DENSE_RMSE, "%s, %d ranks: RMSE %.3f from the fixed steps"
                      % (scene, n, e_fixed))
            elif shortened:
                fixed = frames[scene + "_fixed"]
                print("%s, %d ranks: rank 0 samples %d shortened, %d fixed (%.2fx)"
                      % (scene, n, frame["samples"], fixed["samples"],
                         frame["samples"] / max(fixed["samples"], 1)))
                check(frame["samples"] > 1.05 * fixed["samples"],
                      "%s, %d ranks: rank 0 took %d samples, %d with fixed steps"
                      % (scene, n, frame["samples"], fixed["samples"]))
                other = ovtest.read_png(os.path.join(out, "np1_%s_fixed.png" % scene))
                e_fixed = ovtest.rmse(img, other)
                print("%s, %d ranks vs fixed steps on 1: RMSE %.3f" % (scene, n, e_fixed))
                check(e_fixed >= MIN_FIXED_RMSE, "%s, %d ranks: equals the fixed-step image "
                      "(RMSE %.3f)" % (scene, n, e_fixed))
        if scene == "min_groups" and n == 4:
            check(frame["members"] == 2, "min_groups, 4 ranks: %d members, not 2"
                  % frame["members"])
finish()
