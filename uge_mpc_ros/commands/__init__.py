"""Subcommands of ``uge-mpc`` (see ``uge_mpc_ros.cli``)."""
