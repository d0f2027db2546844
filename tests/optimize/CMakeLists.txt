# optimize tests
