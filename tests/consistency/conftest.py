import background


def pytest_collection_finish(session):
    """Start the background commands of every selected test's module: SIM_SCRIPT (the
    simulator on) or PTX_SCRIPT (off), a command or a tuple of them."""
    for item in session.items:
        for attr, simulator in (("SIM_SCRIPT", True), ("PTX_SCRIPT", False)):
            commands = getattr(item.module, attr, None) or ()
            for command in (commands,) if isinstance(commands, str) else commands:
                background.launch(command, simulator)
