terrain: small_hills.pcd
config: !tag
