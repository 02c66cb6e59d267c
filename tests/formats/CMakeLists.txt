exvis_add_tests(LIBS exvis_formats TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json)
