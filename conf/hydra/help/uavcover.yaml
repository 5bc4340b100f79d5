# `uavcover --help`: what the command does, its config groups, examples, and every key with
# its value and unit. The key listing is generated from the structured config's docstrings
# (uavcover/config.py, read by uavcover/keyhelp.py), so it cannot drift from the schema.
app_name: uavcover

header: |
  uavcover: plan and fly one coverage mission of a small fixed-wing UAV over a region, with
  the receding-horizon planner of Gramajo & Shankar (IJAE 2017) or a survey pattern, under a
  battery (or time) budget, on the 3-DOF kinematic model or the 6-DOF 1/10-scale Navion.
  A run writes trajectory.csv, summary.json, mission.png (north up), mission.geojson,
  mission.plan (QGroundControl), mission.waypoints (Mission Planner) and mission.kml into
  its run folder (outputs/<date>/<time>/, or
  hydra.run.dir=...); -m runs a sweep (conf/experiment/) into results/.
  The local frame is x = north, y = east [m]; headings are degrees clockwise from north.

footer: |
  Bad input: one line naming the key and what is allowed, exit status 2, no files.
  README.md has the reference; --hydra-help shows Hydra's own flags and groups.

template: |
  ${hydra.help.header}
  == Config groups (group=option; the key listing below shows the options chosen) ==

  $APP_CONFIG_GROUPS
  == Examples ==

    uavcover turn_rates.bound_rad_s=0.3142
        the paper's Fig. 10 mission (tau = 6 s, range +-0.3142 rad/s, 6-DOF); plain
        `uavcover` flies the range of eq. (3), +-0.770 rad/s
    uavcover region=de_rye_strip planner=boustrophedon sim=kinematic
        a shipped real field flown with a lawnmower survey on the 3-DOF model
    uavcover -m experiment=fig12
        one experiment's sweep: results/fig12.csv and the run cache
    uavcover region=my_field.geojson      (or my_field.kml, .kmz, .shp, .zip, .gpkg)
        your own field, in WGS84 or its file's CRS; no-fly zones and entry/exit from it
    uavcover --cfg job
        print every key of the composed config with its value, unit and meaning

  == Keys (key=value; value, then [unit] and meaning) ==

  ${uavcover_keys:}
  ${hydra.help.footer}
