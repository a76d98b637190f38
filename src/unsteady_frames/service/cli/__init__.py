"""The command-line subcommands beside the server: ``analyze``, ``figure``, ``batch``.

Each runs the service's own request handling in this process, without a
server, and writes the bytes the HTTP answer would have.  ``unsteady_frames.service.cli.main``
dispatches to them.
"""
