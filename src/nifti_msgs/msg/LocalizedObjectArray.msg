Header header
LocalizedObject[] objects
