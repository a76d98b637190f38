"""The command line: the server, and the subcommands ``analyze``, ``figure``, ``batch``.

Each subcommand runs the service's own request handling in this process, without a
server, and writes the bytes the HTTP answer would have;
:mod:`unsteady_frames.service.cli.main` dispatches to them.

The top layer: may import every other package of the service and the core; none imports
it.
"""
