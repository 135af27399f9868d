# 3dlm_icp.yaml -- paper 001 (3D Localised Mapping), chapter 4 with the ICP-only registration
# (section 4.2.3, Table 5.5): clouds filtered as Table B.1, posed by the localizer
# (T_K^G = T_R^G T_K^R), ICP (Table B.4) to the last cloud in the map, accepted when the fitness
# is below 0.01, forced in at the localizer pose after 3 rejections; map re-voxelized at 2 cm.
type: 3dlm
mapper_3dlm:
  filters:
    pass_through: {axis: z, min_m: 0, max_m: 6}
    voxel_grid: {leaf_size_m: 0.02}
    outlier_removal: {mean_k: 50, stddev_mul: 1}
    mls_enabled: true
  registration: icp
  icp:
    backend: fast             # rgbdlab's AlignIcpFast: PCL's gates, stopping rules and fitness
    metric: point_to_point    # as PCL's SVD estimation (3DLM Table B.4)
    max_correspondence_m: 0.15
    max_iterations: 500
    transformation_epsilon: 1.0e-5
  decision:
    max_fitness: 0.01
    max_consecutive_rejections: 3
  map:
    voxel_size_m: 0.02
