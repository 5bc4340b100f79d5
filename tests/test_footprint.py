"""Issue 12, item 5: the camera sensor model. The disc's sweep is the paper's; a camera's
footprint is a heading-aligned rectangle whose sweep is exact to a fine raster, its GSD,
swath and trigger distance are the pinhole camera's, and survey lanes are spaced by the
sidelap."""

import json
import math

import numpy as np
import pytest
import shapely
from conftest import compose_scenario, run_in_process

from uavcover.coverage import CoverageMap, parse_region, sweep
from uavcover.footprint import Disk, Rectangle, footprint_of
from uavcover.params import Camera, ParameterError, paper_square_wkt
from uavcover.planners.survey import SurveySettings

CAMERA = Camera()  # 13.2 x 8.8 mm, f 8.8 mm, 5472 x 3648 px, at 121.92 m
RECT = footprint_of(CAMERA)


def turn(psi0: float, omega: float, speed: float = 14.2405, dt: float = 0.1, n: int = 120):
    """Samples of a constant-rate turn from (200, 300) (x north, y east, psi clockwise)."""
    psi = psi0 + omega * dt * np.arange(n + 1)
    x = 200.0 + np.concatenate(([0.0], np.cumsum(speed * dt * np.cos(psi[:-1]))))
    y = 300.0 + np.concatenate(([0.0], np.cumsum(speed * dt * np.sin(psi[:-1]))))
    return x, y, psi


def test_the_disk_sweeps_exactly_what_coverage_sweep_does():
    x, y, psi = turn(0.3, 0.31, n=300)  # longer than a sweep chunk
    disk = Disk(50.0)
    for k in (1, 2, 60, 301):
        assert shapely.equals_exact(disk.sweep(x[:k], y[:k], psi[:k]), sweep(x[:k], y[:k], 50.0))
    assert footprint_of(compose_scenario([]).sensor) == disk


def test_a_straight_line_sweeps_length_times_swath_plus_one_footprint():
    length = 300.0
    for psi in (0.0, 0.7, math.pi / 2, 2.5):
        s = np.linspace(0.0, length, 31)
        x, y = 100.0 + s * math.cos(psi), 100.0 + s * math.sin(psi)
        seen = RECT.sweep(x, y, np.full_like(x, psi))
        want = length * RECT.across_m + RECT.along_m * RECT.across_m
        assert seen.area == pytest.approx(want, rel=1e-9)
        # the long side lies across the track: the footprint is swath wide, sideways
        side = shapely.LineString([(50.0, 0.0), (50.0, 1000.0)])
        if psi == 0.0:  # flying north along y = 100: the swath spans y = 100 +- swath / 2
            assert shapely.intersection(seen, side).length == pytest.approx(RECT.across_m)


def raster_area(x, y, psi, cell: float = 0.25) -> float:
    """The union of the footprints at samples 1 / 20 of a step apart, counted in cells."""
    fine = np.linspace(0, len(x) - 1, 20 * (len(x) - 1) + 1)
    xs, ys = np.interp(fine, np.arange(len(x)), x), np.interp(fine, np.arange(len(x)), y)
    ps = np.interp(fine, np.arange(len(x)), psi)
    union = shapely.union_all(shapely.polygons(RECT.corners(xs, ys, ps)))
    minx, miny, maxx, maxy = union.bounds
    gx = np.arange(minx, maxx, cell) + cell / 2
    gy = np.arange(miny, maxy, cell) + cell / 2
    inside = 0
    for row in np.array_split(gy, 16):  # 16 bands of cell centres, tested in one go each
        px, py = np.meshgrid(gx, row)
        inside += int(shapely.contains_xy(union, px.ravel(), py.ravel()).sum())
    return inside * cell * cell


@pytest.mark.parametrize("omega", [0.3142, 0.77])
def test_the_swept_rectangle_on_a_turn_matches_a_fine_raster_within_1_pct(omega):
    x, y, psi = turn(0.4, omega, n=60)  # one 6 s step at the bound (0.77: eq. (3)'s w_max)
    exact = RECT.sweep(x, y, psi).area
    assert exact == pytest.approx(raster_area(x, y, psi), rel=0.01)


def test_gsd_swath_and_trigger_distance_of_a_known_camera():
    cam = Camera(altitude_m=100.0)
    assert cam.swath_m == pytest.approx(100.0 * 13.2 / 8.8)  # 150 m across the track
    assert cam.along_m == pytest.approx(100.0)
    assert cam.gsd_cm_px == pytest.approx(100.0 * 100.0 * 13.2 / (8.8 * 5472))  # 2.74 cm/px
    assert cam.trigger_distance_m == pytest.approx(25.0)  # 100 m (1 - 0.75)
    assert cam.lane_spacing_m == pytest.approx(45.0)  # 150 m (1 - 0.70)
    assert cam.photo_count(100.0) == 5 and cam.photo_count(99.0) == 4
    assert RECT.half_width_m == pytest.approx(0.5 * CAMERA.swath_m)
    assert RECT.reach_m == pytest.approx(0.5 * math.hypot(CAMERA.swath_m, CAMERA.along_m))


def test_survey_lanes_are_spaced_by_the_sidelap_and_the_disc_by_the_side_overlap():
    settings = SurveySettings(side_overlap_pct=2.0)
    assert settings.lane_spacing_m(Disk(50.0)) == 98.0  # 2 r (1 - 2 %)
    cam = compose_scenario(["sensor=camera", "sensor.sidelap_pct=60", "sim.altitude_m=100"])
    assert isinstance(footprint_of(cam.sensor), Rectangle)
    assert settings.lane_spacing_m(footprint_of(cam.sensor)) == pytest.approx(150.0 * 0.4)


def test_a_camera_coverage_map_covers_the_rectangle_sweep():
    cmap = CoverageMap(parse_region(paper_square_wkt()), RECT)
    x = np.linspace(300.0, 500.0, 21)
    y = np.full_like(x, 400.0)
    new = cmap.add(x, y, np.zeros_like(x))
    assert new == pytest.approx(200.0 * RECT.across_m + RECT.along_m * RECT.across_m)
    assert cmap.add(x, y, np.zeros_like(x)) == pytest.approx(0.0, abs=1e-6)


@pytest.mark.parametrize(
    "key, value",
    [
        ("sensor.sensor_width_mm", 0),
        ("sensor.sensor_height_mm", -1),
        ("sensor.focal_length_mm", 0),
        ("sensor.image_width_px", 0),
        ("sensor.image_height_px", -3),
        ("sensor.frontlap_pct", 100),
        ("sensor.sidelap_pct", -5),
    ],
)
def test_bad_camera_keys_are_parameter_errors_naming_the_key(key, value):
    with pytest.raises(ParameterError, match=key.replace(".", r"\.")):
        compose_scenario(["sensor=camera", f"{key}={value}"])


@pytest.mark.parametrize(
    "override, words",
    [
        ("sensor.sidelap_pct=100", ["sensor.sidelap_pct", "[0, 95]"]),
        ("sensor.focal_length_mm=0", ["sensor.focal_length_mm", "> 0 [mm]"]),
        ("sensor.image_width_px=2.5", ["sensor.image_width_px"]),
        ("sensor.kind=lidar", ["sensor", "camera, disk"]),
    ],
)
def test_a_bad_camera_key_exits_2_with_one_line(tmp_path, override, words):
    proc = run_in_process(["sensor=camera", override, "hydra.run.dir=run"], tmp_path)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert all(w in lines[0] for w in words), lines[0]
    assert list(tmp_path.iterdir()) == []


def test_a_camera_boustrophedon_mission_runs_and_reports_its_photos(tmp_path):
    args = ["planner=boustrophedon", "sensor=camera", "sim=kinematic", "plot=false"]
    proc = run_in_process([*args, "hydra.run.dir=run"], tmp_path)
    assert proc.returncode == 0, proc.stderr
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["gsd_cm_px"] == pytest.approx(CAMERA.gsd_cm_px)
    assert summary["swath_m"] == pytest.approx(CAMERA.swath_m)
    assert summary["trigger_distance_m"] == pytest.approx(CAMERA.trigger_distance_m)
    assert summary["photo_count"] == CAMERA.photo_count(summary["distance_flown_m"]) > 1
    assert summary["camera_radius_m"] is None and summary["coverage_pct"] > 50
    plan = json.loads((tmp_path / "run" / "mission.plan").read_text())
    triggers = [i["params"][0] for i in plan["mission"]["items"] if i["command"] == 206]
    assert triggers == [pytest.approx(CAMERA.trigger_distance_m), 0.0]


def test_a_disc_mission_reports_no_photo_figures(tmp_path):
    proc = run_in_process(
        ["sim=kinematic", "planner=boustrophedon", "plot=false", "hydra.run.dir=r"], tmp_path
    )
    assert proc.returncode == 0, proc.stderr
    summary = json.loads((tmp_path / "r" / "summary.json").read_text())
    assert not {"gsd_cm_px", "swath_m", "trigger_distance_m", "photo_count"} & set(summary)
    assert summary["camera_radius_m"] == 50.0
