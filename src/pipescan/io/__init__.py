"""The edges of the pipeline: the config file (TOML -> domain objects, the only place that knows
file keys) and the writers of the files a plan produces."""
