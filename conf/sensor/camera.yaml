# A nadir frame camera at sim.altitude_m (uavcover/footprint.py): a rectangle h w / f across
# the track by h h_s / f along it, turning with the heading; survey lanes swath (1 -
# sidelap / 100) apart, a photo every along (1 - frontlap / 100), and the summary's
# gsd_cm_px, swath_m, trigger_distance_m and photo_count. Defaults: a 1" 20 MP camera with
# an 8.8 mm lens (DJI Phantom 4 Pro's FC6310), 75 % frontlap, 70 % sidelap.
kind: camera
