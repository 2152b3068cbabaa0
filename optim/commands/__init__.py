"""Sub-commands of the ``optim`` command line (light modules: heavy imports inside ``run``)."""
