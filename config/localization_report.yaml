# The report's localization, to reproduce it: explore.launch localization_sensors:=beacons (no
# LiDAR, no recovery) localization_params:=$(find entropy_explorer)/config/localization_report.yaml,
# loaded over config/localization.yaml: a fixed 1000 particles (no KLD-sampling) and the
# report's association:
# the nearest beacon within association_radius_m, several observations of a step may take one
# beacon, every new beacon confirmed at once and never dropped, duplicates never merged.
kld:
  enabled: false
association: radius
mapper:
  confirm_observations: 1
  tentative_timeout_steps: 0
  merge_chi2: 0.0
