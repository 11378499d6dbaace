# The report's beacon association, to reproduce it: loaded over config/localization.yaml with
# localization_params:=$(find entropy_explorer)/config/association_report.yaml. The nearest
# beacon within association_radius_m, several observations of a step may take one beacon, every
# new beacon is confirmed at once and never dropped, duplicates are never merged.
association: radius
mapper:
  confirm_observations: 1
  tentative_timeout_steps: 0
  merge_chi2: 0.0
