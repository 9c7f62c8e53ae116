# The game's own config classes that mods extend without repeating `skeletonName`, and the
# skeleton the game gives them (Arma 3's CfgMovesMaleSdr and CfgGesturesMale both set
# skeletonName = "OFP2_ManSkeleton"). A moves or gestures class that sets no skeletonName
# of its own and inherits none from the configs read takes its skeleton from here, by class
# name (ignoring case). Read by rtmschema.config.model; findings cite this file and line.
CfgMovesMaleSdr: OFP2_ManSkeleton
CfgGesturesMale: OFP2_ManSkeleton
