import background


def pytest_collection_finish(session):
    for item in session.items:
        for attr, simulator in (("SIM_SCRIPT", True), ("PTX_SCRIPT", False)):
            script = getattr(item.module, attr, None)
            if script:
                background.launch(script, simulator)
