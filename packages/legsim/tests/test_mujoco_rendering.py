"""MuJoCo off-screen rendering: one GL context per process, shared by every simulator's renderers."""

import numpy as np

import legsim


def test_mujoco_simulators_alive_together_render_their_own_scenes():
    """Renderers share the process's GL context; each must still draw its own model into its own framebuffer."""
    near, far = legsim.make("mujoco", "box", seed=3), legsim.make("mujoco", "box", seed=3)
    try:
        T = far.object_pose("box")
        T[0, 3] += 0.08  # the second scene's box sits 8 cm farther away
        far.set_object_pose("box", T)
        alone = near.capture().depth
        far_depth = far.capture().depth
        assert np.abs(far_depth - alone).max() > 0.05
        np.testing.assert_array_equal(near.capture().depth, alone)  # interleaved: unchanged
        far.close()
        np.testing.assert_array_equal(near.capture().depth, alone)  # the other closed: still drawing
        rebuilt = legsim.make("mujoco", "box", seed=3)
        np.testing.assert_array_equal(rebuilt.capture().depth, alone)
        rebuilt.close()
    finally:
        near.close()
        far.close()
