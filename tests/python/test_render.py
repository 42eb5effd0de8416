"""Simulation.render: an (H, W, 3) uint8 frame, drawn as the command line's frames are."""
import numpy as np
import pytest

import particlebox as pb

pytestmark = pytest.mark.skipif(not pb._core._has_render, reason="built without the renderer")

# DrawOptions' defaults (render/particle_renderer.hpp), 0..1 -> 0..255
FLAT = np.array([0.30, 0.62, 0.92]) * 255
BACKGROUND = np.array([0.12, 0.13, 0.16]) * 255


def near(img, rgb, tol=1.5):
    return np.all(np.abs(img.astype(float) - rgb) <= tol, axis=2)


def test_render_shape_and_a_disk_where_the_particle_is(tmp_path):
    scene = tmp_path / "one.toml"
    scene.write_text('name = "one"\n[box]\nwidth = 1.0\nheight = 1.0\n'
                     '[[particle]]\nx = 0.25\ny = 0.5\nradius = 0.1\n')
    sim = pb.Simulation(scene)  # a path
    img = sim.render(400, 300, color="flat", overlay="off")
    assert img.shape == (300, 400, 3) and img.dtype == np.uint8
    # the box interior (background colour) fixes the scale: pixels per metre
    ys, xs = np.nonzero(near(img, BACKGROUND))
    left, right, top, bottom = xs.min(), xs.max(), ys.min(), ys.max()
    scale = (right - left + 1) / 1.0
    assert (bottom - top + 1) == pytest.approx(scale, abs=2)  # a square box stays square
    def disk(image):
        """The pixels of the box interior that are not background: the disk, its spot, its rim."""
        inside = image[top:bottom + 1, left:right + 1]
        y, x = np.nonzero(~near(inside, BACKGROUND))
        return left + x, top + y, near(inside, FLAT).sum()

    disk_x, disk_y, flat = disk(img)
    # the disk's centre at (0.25, 0.5) m, y up in the box and down in the image; within a pixel
    assert disk_x.mean() + 0.5 == pytest.approx(left + 0.25 * scale, abs=1.0)
    assert disk_y.mean() + 0.5 == pytest.approx(bottom + 1 - 0.5 * scale, abs=1.0)
    # its area is pi r^2 to within the antialiased rim (one pixel around: 2 pi r px)
    area = np.pi * (0.1 * scale) ** 2
    assert disk_x.size == pytest.approx(area, abs=2 * np.pi * 0.1 * scale)
    assert flat > 0.8 * area  # most of it in the flat colour (the rest: the spot, the rim)
    # moved through the setter, the next frame shows it there
    sim.set_positions(np.array([[0.75, 0.5]]))
    disk_x, disk_y, _ = disk(sim.render(400, 300, color="flat", overlay="off"))
    assert disk_x.mean() + 0.5 == pytest.approx(left + 0.75 * scale, abs=1.0)


def test_render_is_the_frame_particlebox_run_writes(cli, tmp_path):
    PIL = pytest.importorskip("PIL.Image")
    cli("run", "friction", "--frames", "--size", "320x240", "--tmax", "0.01", "--out", tmp_path, "--quiet")
    frame = np.asarray(PIL.open(tmp_path / "frames" / "frame_00000.png").convert("RGB"))
    sim = pb.Simulation(pb.load_scene("friction", {"run.t_max": 0.01}))
    img = sim.render(320, 240)
    assert frame.shape == img.shape
    np.testing.assert_array_equal(img, frame)  # the same drawing, pixel for pixel


def test_render_rejects_bad_arguments():
    sim = pb.Simulation("friction")
    with pytest.raises(ValueError, match="accepted 16..8192"):
        sim.render(8, 8)
    with pytest.raises(ValueError, match="accepted flat, speed or spin"):
        sim.render(64, 64, color="rainbow")
    with pytest.raises(ValueError, match="accepted auto, side, top, bottom or off"):
        sim.render(64, 64, overlay="left")


def test_render_from_two_threads():
    """Frames of two simulations drawn from two threads at once come out as from one."""
    import threading
    sims = [pb.Simulation("friction"), pb.Simulation("friction")]
    want = pb.Simulation("friction").render(160, 120)
    got = [None, None]

    def draw(k):
        for _ in range(5):
            got[k] = sims[k].render(160, 120)

    threads = [threading.Thread(target=draw, args=(k,)) for k in (0, 1)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for g in got:
        np.testing.assert_array_equal(g, want)
