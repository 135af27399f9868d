# 3dlm_sacia_icp.yaml -- paper 001 (3D Localised Mapping), chapter 4 with the SAC-IA + ICP
# registration (section 4.2.4, Table 5.4): as 3dlm_icp.yaml, but when ICP alone is not acceptable
# a SAC-IA alignment on FPFH features (Tables B.2, B.3) gives a second guess that ICP refines.
type: 3dlm
mapper_3dlm:
  filters:
    pass_through: {axis: z, min_m: 0, max_m: 6}
    voxel_grid: {leaf_size_m: 0.02}
    outlier_removal: {mean_k: 50, stddev_mul: 1}
    mls_enabled: true
  registration: sac_ia_icp
  icp:
    backend: fast             # rgbdlab's AlignIcpFast: PCL's gates, stopping rules and fitness
    metric: point_to_point    # as PCL's SVD estimation (3DLM Table B.4)
    max_correspondence_m: 0.15
    max_iterations: 500
    transformation_epsilon: 1.0e-5
  sac_ia:
    voxel_size_m: 0.06
    normal_radius_m: 0.2
    fpfh_radius_m: 0.3
    min_sample_distance_m: 0.4
    max_correspondence_m: 0.3
    max_iterations: 1000
  decision:
    max_fitness: 0.01
    max_consecutive_rejections: 3
  map:
    voxel_size_m: 0.02
