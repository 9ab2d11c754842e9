import simulated


def pytest_collection_finish(session):
    for item in session.items:
        script = getattr(item.module, "SIM_SCRIPT", None)
        if script:
            simulated.launch(script)
