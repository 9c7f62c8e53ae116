"""The game's config files: ``model.cfg`` skeletons (:mod:`.modelcfg`)."""
