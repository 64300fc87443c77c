"""Grids from numpy arrays and ROS maps, worlds and moving obstacles."""

import pathlib
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import ddmr

REPO = pathlib.Path(__file__).resolve().parents[3]
TURTLEBOT = REPO / "crates/ddmr-occupancy-grid/tests/data/turtlebot3_world/map.yaml"


def test_array_convention_row_zero_is_the_bottom():
    cells = np.zeros((4, 6), dtype=bool)
    cells[0, 5] = True  # iy = 0 (bottom row), ix = 5
    grid = ddmr.Grid.from_array(cells, 0.5, origin=(-1.0, 2.0))
    assert (grid.width, grid.height, grid.shape) == (6, 4, (4, 6))
    assert grid.origin == (-1.0, 2.0)
    assert grid.bounds == ((-1.0, 2.0), (2.0, 4.0))
    assert grid.is_occupied_cell(5, 0) and grid.count_occupied() == 1
    assert not grid.is_free(-1.0 + 5.25 * 0.5, 2.1)
    assert grid.world_to_cell(-1.0 + 5.25 * 0.5, 2.1) == (5, 0)
    np.testing.assert_array_equal(grid.to_array(), cells)
    flipped = ddmr.Grid.from_array(cells, 0.5, flip_y=True)
    assert flipped.is_occupied_cell(5, 3)
    np.testing.assert_array_equal(flipped.to_array(flip_y=True), cells)


@pytest.mark.parametrize("dtype", [bool, np.uint8])
@pytest.mark.parametrize("layout", ["C", "F", "strided"])
def test_any_layout_reads_the_same_cells(dtype, layout):
    rng = np.random.default_rng(3)
    base = rng.random((60, 90)) < 0.2
    if layout == "C":
        cells = np.ascontiguousarray(base)
    elif layout == "F":
        cells = np.asfortranarray(base)
    else:
        big = np.zeros((120, 180), dtype=bool)
        big[::2, ::2] = base
        cells = big[::2, ::2]
    if dtype is np.uint8:
        cells = cells.view(np.uint8) * np.uint8(7)  # any non-zero value is occupied
        cells = np.asfortranarray(cells) if layout == "F" else cells
    grid = ddmr.Grid.from_array(cells, 0.1)
    np.testing.assert_array_equal(grid.to_array(), base)


def test_the_grid_keeps_no_reference_to_the_array():
    cells = np.zeros((10, 10), dtype=bool)
    grid = ddmr.Grid.from_array(cells, 1.0)
    cells[:] = True
    assert grid.count_occupied() == 0


MEMORY_PROBE = textwrap.dedent(
    """
    import sys, tracemalloc
    import numpy as np
    import ddmr

    def reset_peak_rss():
        # Linux: writing 5 to clear_refs resets the peak resident set (VmHWM).
        with open("/proc/self/clear_refs", "w") as f:
            f.write("5")

    def peak_rss():
        for line in open("/proc/self/status"):
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) * 1024
        raise RuntimeError("no VmHWM")

    dtype, order, extra_copy = sys.argv[1], sys.argv[2], sys.argv[3] == "copy"
    cells = np.zeros((2000, 2000), dtype=dtype, order=order)
    cells[::7, ::3] = 1
    ddmr.Grid.from_array(np.zeros((2, 2), bool), 1.0)  # warm up the module
    tracemalloc.start()
    reset_peak_rss()
    before = peak_rss()
    if extra_copy:  # the probe's own check: a copy is seen
        copy = np.array(cells, order="C", copy=True)
        del copy
    grid = ddmr.Grid.from_array(cells, 0.05)
    growth = peak_rss() - before
    _, traced_peak = tracemalloc.get_traced_memory()
    assert grid.count_occupied() == int(np.count_nonzero(cells))
    print(cells.nbytes, traced_peak, growth, grid.storage_bytes)
    """
)


def probe(dtype: str, order: str, extra_copy: bool = False) -> "list[int]":
    out = subprocess.run(
        [sys.executable, "-c", MEMORY_PROBE, dtype, order, "copy" if extra_copy else "-"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout.split()
    return [int(v) for v in out]


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc/self")
def test_the_memory_probe_sees_a_copy():
    nbytes, traced_peak, growth, _ = probe("bool", "C", extra_copy=True)
    assert traced_peak >= nbytes and growth >= nbytes * 9 // 10


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc/self")
@pytest.mark.parametrize("dtype,order", [("bool", "C"), ("uint8", "C"), ("bool", "F"), ("uint8", "F")])
def test_a_2000_by_2000_grid_is_copied_at_most_once(dtype, order):
    """Python-side (numpy) allocations are traced by tracemalloc; the Rust
    side shows in the process's peak resident memory. A bool or uint8 array
    is read in place; the one copy is the grid's bit set, an eighth of it."""
    nbytes, traced_peak, growth, storage = probe(dtype, order)
    assert nbytes == 4_000_000
    assert storage == (2000 * 2000 + 63) // 64 * 8  # one bit per cell
    assert traced_peak < nbytes // 10, "numpy made a copy of the array"
    assert growth < nbytes, "more than one copy's worth of memory was allocated"


def read_pgm(path: pathlib.Path) -> np.ndarray:
    """A minimal P5 reader (comments allowed), independent of the Rust one."""
    data = path.read_bytes()
    tokens, i = [], 0
    while len(tokens) < 4:
        while data[i : i + 1].isspace():
            i += 1
        if data[i : i + 1] == b"#":
            while data[i : i + 1] != b"\n":
                i += 1
            continue
        j = i
        while not data[j : j + 1].isspace():
            j += 1
        tokens.append(data[i:j])
        i = j
    assert tokens[0] == b"P5"
    width, height, maxval = int(tokens[1]), int(tokens[2]), int(tokens[3])
    assert maxval < 256
    return np.frombuffer(data[i + 1 : i + 1 + width * height], dtype=np.uint8).reshape(height, width)


def test_ros_map_agrees_with_an_independent_reader():
    grid = ddmr.Grid.from_ros_map(TURTLEBOT)
    pixels = read_pgm(TURTLEBOT.with_name("map.pgm")).astype(float)
    p = (255.0 - pixels) / 255.0  # negate: 0
    free = p < 0.196
    occupied_or_unknown = ~free
    expected = occupied_or_unknown[::-1, :]  # image row 0 is the top
    assert grid.resolution == 0.05 and grid.origin == (-10.0, -10.0)
    np.testing.assert_array_equal(grid.to_array(), expected)
    unknown_free = ddmr.Grid.from_ros_map(TURTLEBOT, unknown_is_occupied=False)
    np.testing.assert_array_equal(unknown_free.to_array(), (p > 0.65)[::-1, :])


def test_ros_map_round_trip(tmp_path):
    cells = np.random.default_rng(1).random((30, 40)) < 0.3
    grid = ddmr.Grid.from_array(cells, 0.25, origin=(1.5, -2.0))
    yaml = grid.save_ros_map(tmp_path, "m")
    again = ddmr.Grid.from_ros_map(yaml)
    assert again == grid
    assert ddmr.Grid.from_text(grid.to_text(), 0.25, (1.5, -2.0)) == grid


def test_world_queries_and_moving_obstacles():
    grid = ddmr.Grid(100, 100, 0.1)
    grid.fill_rect((4.0, 0.0), (4.5, 6.0))
    disc = ddmr.MovingObstacle(ddmr.Shape.disc(0.5), (8.0, 1.0), (8.0, 9.0), 1.0)
    world = ddmr.World(grid, robot_radius=0.2, obstacles=[disc])
    assert not world.is_free(4.2, 3.0)
    assert not world.is_free(8.0, 5.0, t=4.0)
    assert world.is_free(8.0, 5.0, t=0.0)
    assert world.segment_is_free((1.0, 8.0), (9.0, 8.0), 0.0, 2.0, 0.01)
    assert not world.segment_is_free((1.0, 8.0), (9.0, 8.0), 0.0, 8.0, 0.01)
    assert disc.position_at(4.0) == (8.0, 5.0)
    assert disc.contains_at(8.0, 5.2, 4.0) and not disc.contains_at(8.0, 5.2, 0.0)
    assert world.obstacles[0].policy == "stop" and len(world.obstacles) == 1
    world.add_obstacle(ddmr.MovingObstacle(ddmr.Shape.rectangle(1.0, 2.0), (2.0, 8.0)))
    assert len(world.obstacles) == 2 and not world.is_free(2.0, 8.0)
    snapshot = world.snapshot(4.0)
    assert not snapshot.is_free(8.0, 5.0)
    field = world.distance_field()
    assert field.shape == (100, 100) and field[0, 0] == pytest.approx(4.0, abs=0.06)
    p = world.sample_free(7)
    assert p == world.sample_free(7) and world.is_free(*p)
    assert world.nearest_free((4.2, 3.0)) is not None
    shapes = [ddmr.Shape.polygon([(0, 0), (1, 0), (0, 1)]), ddmr.Shape.regular_polygon(6, 0.5)]
    assert [s.kind for s in shapes] == ["polygon", "polygon"]
    assert ddmr.Shape.disc(0.5).outline(16).shape == (16, 2)


def test_ping_pong_and_loop_policies():
    pp = ddmr.MovingObstacle(ddmr.Shape.disc(0.1), (0.0, 0.0), (2.0, 0.0), 1.0, policy="ping_pong")
    lp = ddmr.MovingObstacle(ddmr.Shape.disc(0.1), (0.0, 0.0), (2.0, 0.0), 1.0, policy="loop")
    assert pp.position_at(3.0) == pytest.approx((1.0, 0.0))
    assert lp.position_at(3.0) == pytest.approx((1.0, 0.0))
    assert pp.position_at(1.5) == pytest.approx((1.5, 0.0))
    assert pp.position_at(2.5) == pytest.approx((1.5, 0.0))
    assert lp.position_at(2.5) == pytest.approx((0.5, 0.0))
